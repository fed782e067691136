#!/usr/bin/env python3
"""DEM throughput benchmark: pour and settle spheres and clumps (scene `pour`, the LIGGGHTS
peer scene ../shared/peers/liggghts/in.settle) and run the peer in the same benchmark run.

Runs, each on one rank unless --np says otherwise:
  1. N = 10,000 monodisperse spheres, L = 0.20 m: Talus and LIGGGHTS (peers/liggghts/run.sh)
  2. N = 50,000 monodisperse spheres, L = 0.45 m: Talus and LIGGGHTS (skipped with --quick)
  3. a polydisperse pour with a 10:1 size ratio (3-30 mm, Talus only)
  4. a pour of 8-sphere clumps (cases/shapes/elongated.shape, Talus only)
and reports sphere-steps per second (spheres x steps / wall time of the time steps; LIGGGHTS:
its "Loop time" of the pour+settle and settled runs, insertion excluded on both sides), the
CPU-time rates (user + sys of the whole process, less sensitive to a loaded machine), and the
bulk packing fractions of both codes (in.settle's core-box measure). The 10:1 and clump pours
measure throughput only: they stop at 0.4-0.5 s, while some grains still fall or bounce, and a
settled 10:1 bed (47 mm under 30 mm grains) is too thin for the core box, 5 d_max high.
The last line reads
  sphere-steps/s talus=<rate> liggghts=<rate> ratio=<talus/liggghts>
for the 10,000-sphere pour on one rank.

Usage (from the source directory, after building):
  /usr/bin/python3 tests/benchmarks/pour_benchmark.py [--talus build/talus] [--quick] [--np 1]
"""
import argparse
import csv
import os
import re
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
PEER = os.path.join(os.path.dirname(SOURCE), "shared", "peers", "liggghts", "run.sh")


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_talus(talus, np_, args, label):
    out = tempfile.mkdtemp(prefix="talus_bench_")
    cmd = [talus, "-options_file", os.path.join(SOURCE, "cases", "pour", "pour.opts"),
           "-output_dir", out, "-progress_interval", "100000"] + args
    if np_ > 1:
        cmd = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(np_)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS="1", TALUS_DIR=SOURCE)
    cpu0, wall0 = child_cpu(), time.time()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    cpu, wall = child_cpu() - cpu0, time.time() - wall0
    if proc.returncode != 0:
        sys.exit(f"{label}: talus failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    with open(os.path.join(out, "pour.csv")) as f:
        row = {k: float(v) for k, v in next(csv.DictReader(f)).items()}
    row["cpu_rate"] = row["spheres"] * row["steps"] / cpu
    row["process_wall"] = wall
    print(f"talus    {label:28s} spheres={row['spheres']:.0f} steps={row['steps']:.0f} "
          f"loop={row['seconds']:.2f}s sphere-steps/s={row['sphere_steps_per_s']:.4g} "
          f"(settled {row['settled_sphere_steps_per_s']:.4g}, per CPU-second "
          f"{row['cpu_rate']:.4g}) phi_core={row['phi_core']:.4f} phi_bed={row['phi_bed']:.4f} "
          f"pairs/sphere={row['pairs_per_sphere']:.2f} contacts/sphere={row['contacts_per_sphere']:.2f}",
          flush=True)
    return row


def run_liggghts(n, width, np_, label):
    cpu0 = child_cpu()
    proc = subprocess.run(["bash", PEER, str(n), str(width), str(np_)], capture_output=True,
                          text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    cpu = child_cpu() - cpu0
    if proc.returncode != 0:
        sys.exit(f"{label}: LIGGGHTS failed:\n{proc.stdout}\n{proc.stderr}")
    steps = walls = 0.0
    for m in re.finditer(r"liggghts (pour\+settle|settled)\s+steps=\s*(\d+) wall=\s*([0-9.]+)s",
                         proc.stdout):
        steps += float(m.group(2))
        walls += float(m.group(3))
    phi = float(re.search(r"phi_core=([0-9.eE+-]+)", proc.stdout).group(1))
    rate = n * steps / walls
    cpu_rate = n * (steps + 1) / cpu
    print(f"liggghts {label:28s} spheres={n} steps={steps:.0f} loop={walls:.2f}s "
          f"sphere-steps/s={rate:.4g} (per CPU-second {cpu_rate:.4g}) phi_core={phi:.4f}",
          flush=True)
    return {"rate": rate, "cpu_rate": cpu_rate, "phi_core": phi}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--talus", default=os.path.join(SOURCE, "build", "talus"))
    p.add_argument("--np", type=int, default=1, help="ranks for the 50,000-sphere runs")
    p.add_argument("--quick", action="store_true", help="skip the 50,000-sphere runs")
    a = p.parse_args()
    if not os.path.exists(PEER):
        sys.exit(f"peer benchmark {PEER} not found")

    t10 = run_talus(a.talus, 1, ["-pour_count", "10000", "-pour_width", "0.20"], "N=10000 L=0.20 np=1")
    l10 = run_liggghts(10000, "0.20", 1, "N=10000 L=0.20 np=1")
    if not a.quick:
        run_talus(a.talus, a.np, ["-pour_count", "50000", "-pour_width", "0.45"],
                  f"N=50000 L=0.45 np={a.np}")
        run_liggghts(50000, "0.45", a.np, f"N=50000 L=0.45 np={a.np}")
    # 10:1 polydisperse: 3, 7.5, 15 and 30 mm by mass 10/20/30/40 % (87 % of the spheres are
    # the 3 mm ones); the step is lowered to 2e-5 s for the Hertz time of the small spheres.
    poly = run_talus(a.talus, 1, ["-pour_count", "10000", "-pour_width", "0.20",
                                  "-dem_size_diameters", "0.003,0.0075,0.015,0.03",
                                  "-dem_size_mass_fractions", "0.1,0.2,0.3,0.4", "-dt", "2e-5",
                                  "-t_final", "0.4", "-pour_settle_time", "0.3"],
                     "polydisperse 10:1 N=10000")
    # No quadratic blow-up of the neighbour search: the list holds a few pairs per sphere and
    # a sphere-step costs about what it costs in the monodisperse pour (the skin, 0.4 r_min,
    # is 10 times thinner relative to the large spheres).
    us = lambda r: 1e6 / r["sphere_steps_per_s"]
    print(f"polydisperse 10:1 against monodisperse N=10000: pairs/sphere "
          f"{poly['pairs_per_sphere']:.2f} vs {t10['pairs_per_sphere']:.2f}, time per sphere-step "
          f"{us(poly):.3f} us vs {us(t10):.3f} us (ratio {us(poly) / us(t10):.2f})", flush=True)
    run_talus(a.talus, 1, ["-pour_count", "1250", "-pour_width", "0.20",
                           "-dem_size_diameters", "0.012",
                           "-dem_shapes", "${TALUS_DIR}/cases/shapes/elongated.shape",
                           "-t_final", "0.5", "-pour_settle_time", "0.4"],
              "8-sphere clumps N=1250")
    print(f"packing fraction (core) talus={t10['phi_core']:.4f} liggghts={l10['phi_core']:.4f}")
    print(f"sphere-steps/s per CPU-second talus={t10['cpu_rate']:.4g} "
          f"liggghts={l10['cpu_rate']:.4g} ratio={t10['cpu_rate'] / l10['cpu_rate']:.3f}")
    print(f"sphere-steps/s talus={t10['sphere_steps_per_s']:.4g} liggghts={l10['rate']:.4g} "
          f"ratio={t10['sphere_steps_per_s'] / l10['rate']:.3f}")


if __name__ == "__main__":
    main()
