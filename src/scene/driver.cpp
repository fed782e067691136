// The time loop shared by every scene (see include/talus/scene/driver.hpp).
#include "talus/scene/driver.hpp"

#include <cmath>
#include <cstdio>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/io/checkpoint.hpp"
#include "talus/io/csv.hpp"
#include "talus/scene/scene.hpp"

namespace talus::scene {

namespace {

struct RunOptions {
  std::string scene = "cavity";
  RunContext ctx;
  PetscReal dt_fixed = 0.0;
  PetscReal output_interval = 0.0;
  PetscInt progress_interval = 20;
  PetscInt max_steps = 0;
  PetscReal checkpoint_interval = 0.0;
  std::string checkpoint_file;  // default <output_dir>/checkpoint.h5
  std::string restart_file;
};

PetscErrorCode read_run_options(MPI_Comm comm, RunOptions *o) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Talus run control", "");
  PetscCall(opt::choice(PetscOptionsObject, "-scene", "Scene to run", scenes().names(), o->scene,
                        &o->scene));
  PetscCall(opt::real(PetscOptionsObject, "-t_final", "Simulated time to reach (s)",
                      o->ctx.t_final, &o->ctx.t_final, opt::Positive));
  PetscCall(opt::real(PetscOptionsObject, "-dt_max", "Largest time step of adaptive stepping (s)",
                      o->ctx.dt_max, &o->ctx.dt_max, opt::Positive));
  PetscCall(opt::real(PetscOptionsObject, "-dt",
                      "Fixed time step (s); 0 = adaptive, limited by the scene's stability "
                      "limits and -dt_max",
                      o->dt_fixed, &o->dt_fixed, opt::NonNegative));
  PetscCall(opt::string(PetscOptionsObject, "-output_dir", "Directory for all outputs",
                        o->ctx.output_dir, &o->ctx.output_dir));
  PetscCall(opt::real(PetscOptionsObject, "-output_interval",
                      "Simulated time between snapshots (s); 0 = first and last only",
                      o->output_interval, &o->output_interval, opt::NonNegative));
  PetscCall(opt::integer(PetscOptionsObject, "-progress_interval",
                         "Steps between progress lines", o->progress_interval,
                         &o->progress_interval, 1));
  PetscCall(opt::integer(PetscOptionsObject, "-max_steps",
                         "Stop after this many steps (with -checkpoint_interval, writing a "
                         "checkpoint there); 0 = no limit",
                         o->max_steps, &o->max_steps, 0));
  PetscCall(opt::real(PetscOptionsObject, "-checkpoint_interval",
                      "Simulated time between checkpoints (s); 0 = only when SIGTERM or SIGUSR1 "
                      "arrives",
                      o->checkpoint_interval, &o->checkpoint_interval, opt::NonNegative));
  PetscCall(opt::string(PetscOptionsObject, "-checkpoint_file",
                        "Checkpoint file to write (default <output_dir>/checkpoint.h5)",
                        o->ctx.output_dir + "/checkpoint.h5", &o->checkpoint_file));
  PetscCall(opt::string(PetscOptionsObject, "-restart",
                        "Continue the run from this checkpoint file (empty = start afresh)", "",
                        &o->restart_file));
  PetscOptionsEnd();
  o->ctx.comm = comm;
  o->ctx.restarting = !o->restart_file.empty();
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string format_duration(double seconds) {
  char buffer[64];
  if (!(seconds >= 0) || seconds > 1e9) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60)
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%lds", s);
  return buffer;
}

PetscErrorCode save(MPI_Comm comm, const RunOptions &o, Scene &scene, const io::CheckpointHeader &h) {
  PetscFunctionBeginUser;
  PetscCall(io::write_checkpoint(comm, o.checkpoint_file, h,
                                 [&](PetscViewer v) { return scene.save_checkpoint(v); }));
  PetscCall(PetscPrintf(comm, "Checkpoint written at step %" PetscInt_FMT ", t = %g s: %s\n",
                        h.step, (double)h.t, o.checkpoint_file.c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

PetscErrorCode run(MPI_Comm comm) {
  RunOptions o;
  std::unique_ptr<Scene> scene;
  PetscLogStage setup_stage;
  PetscFunctionBeginUser;
  PetscCall(log::stage("Setup", &setup_stage));
  PetscCall(PetscLogStagePush(setup_stage));
  PetscCall(read_run_options(comm, &o));
  PetscCall(io::make_directory(comm, o.ctx.output_dir));
  PetscCall(scenes().create(comm, o.scene, &scene));
  // Before set-up, which may take long (a deposition).
  PetscCheck(scene->supports_checkpoint() || (o.checkpoint_interval == 0 && o.restart_file.empty()),
             comm, PETSC_ERR_USER_INPUT,
             "Scene '%s' cannot write or read checkpoints yet: remove -checkpoint_interval and "
             "-restart.",
             o.scene.c_str());
  PetscCall(scene->setup(o.ctx));
  PetscCall(opt::check_unused_options(comm));
  PetscBool help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(nullptr, &help));
  if (help) {
    // -help lists the options every part read during set-up; the run itself is not wanted.
    PetscCall(PetscLogStagePop());
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(io::install_stop_signals());
  PetscMPIInt ranks;
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  io::CheckpointHeader state;
  state.scene = o.scene;
  state.signature = scene->checkpoint_signature();
  state.ranks = ranks;
  state.next_output = o.output_interval > 0 ? o.output_interval : PETSC_MAX_REAL;
  const bool restarting = !o.restart_file.empty();
  if (restarting) {
    io::CheckpointHeader expected = state;
    PetscCall(io::read_checkpoint(comm, o.restart_file, expected, &state,
                                  [&](PetscViewer v) { return scene->load_checkpoint(v); }));
    PetscCall(PetscPrintf(comm, "Restarted from %s at step %" PetscInt_FMT ", t = %g s (written on %" PetscInt_FMT " ranks, now %d)\n",
                          o.restart_file.c_str(), state.step, (double)state.t, state.ranks, ranks));
    state.ranks = ranks;
  }
  // Steps shorter than this fraction of t_final at the very end are merged into the last one.
  // Checkpoints at the first step reaching each multiple of the interval, counted the same way
  // in a restarted run as in the uninterrupted one.
  const PetscReal t_tolerance = 1e-12 * o.ctx.t_final;
  PetscReal next_checkpoint = o.checkpoint_interval > 0 ? o.checkpoint_interval : PETSC_MAX_REAL;
  while (next_checkpoint <= state.t + t_tolerance) next_checkpoint += o.checkpoint_interval;

  StepLimit limit;
  PetscCall(scene->stable_step(&limit));
  PetscCheck(o.dt_fixed == 0.0 || o.dt_fixed <= limit.dt, comm, PETSC_ERR_USER_INPUT,
             "The fixed time step -dt %g exceeds the %s stability limit %g s of the initial "
             "state; use -dt %g or less, or -dt 0 for adaptive stepping.",
             (double)o.dt_fixed, limit.reason.c_str(), (double)limit.dt, (double)limit.dt);

  io::CsvWriter series;
  std::vector<std::string> columns{"step", "t", "dt"};
  for (const auto &c : scene->series_columns()) columns.push_back(c);
  if (restarting)
    PetscCall(series.resume(comm, o.ctx.output_dir + "/time_series.csv", columns, "t", state.t));
  else
    PetscCall(series.open(comm, o.ctx.output_dir + "/time_series.csv", columns));
  PetscCall(PetscLogStagePop());

  PetscReal &t = state.t, &next_output = state.next_output;
  PetscInt &step = state.step, &snapshot = state.snapshot;
  if (!restarting) PetscCall(scene->write_snapshot(snapshot++, t));
  bool warned_reduction = false;
  PetscInt checkpoint_step = -1;  // the step of the last checkpoint written
  const double wall_start = MPI_Wtime();
  const PetscReal t_start = t;
  double wall_last = wall_start;
  std::vector<PetscReal> row, values;

  while (t < o.ctx.t_final - t_tolerance && (o.max_steps == 0 || step < o.max_steps)) {
    PetscCall(scene->stable_step(&limit));
    PetscReal dt;
    if (o.dt_fixed > 0) {
      // A user's choice that the flow outgrew: reported as the bad input it is, in one sentence.
      PetscCheck(o.dt_fixed <= limit.dt, comm, PETSC_ERR_USER_INPUT,
                 "At step %" PetscInt_FMT " (t = %g s) the fixed time step -dt %g exceeds the %s "
                 "stability limit %g s; lower -dt or use -dt 0 for adaptive stepping.",
                 step, (double)t, (double)o.dt_fixed, limit.reason.c_str(), (double)limit.dt);
      dt = o.dt_fixed;
    } else {
      dt = o.ctx.dt_max;
      if (limit.dt < dt) {
        if (!warned_reduction)
          PetscCall(PetscPrintf(comm,
                                "Note: the time step is reduced below -dt_max %g to %g by the %s "
                                "limit (adaptive stepping).\n",
                                (double)o.ctx.dt_max, (double)limit.dt, limit.reason.c_str()));
        warned_reduction = true;
        dt = limit.dt;
      }
    }
    dt = PetscMin(dt, o.ctx.t_final - t);
    PetscCall(scene->step(t, dt));
    t += dt;
    ++step;

    PetscCall(scene->series_values(&values));
    row.assign({static_cast<PetscReal>(step), t, dt});
    row.insert(row.end(), values.begin(), values.end());
    PetscCall(series.row(row));

    if (t >= next_output - t_tolerance) {
      PetscCall(scene->write_snapshot(snapshot++, t));
      while (next_output <= t + t_tolerance) next_output += o.output_interval;
    }
    bool stop = false;
    PetscCall(io::stop_requested(comm, &stop));
    if (stop) {
      if (scene->supports_checkpoint()) {
        PetscCall(save(comm, o, *scene, state));
      } else {
        PetscCall(PetscPrintf(comm, "Scene '%s' cannot write checkpoints: none written.\n", o.scene.c_str()));
      }
      PetscCall(PetscPrintf(comm, "Stopped by a signal (SIGTERM or SIGUSR1) at step %" PetscInt_FMT ", t = %g s.\n", step, (double)t));
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    if (t >= next_checkpoint - t_tolerance) {
      PetscCall(save(comm, o, *scene, state));
      checkpoint_step = step;
      while (next_checkpoint <= t + t_tolerance) next_checkpoint += o.checkpoint_interval;
    }
    if (step % o.progress_interval == 0) {
      std::string line;
      PetscCall(scene->progress(&line));
      const double now = MPI_Wtime();
      const double per_step = (now - wall_last) / o.progress_interval;
      const double left = (now - wall_start) / (t - t_start) * (o.ctx.t_final - t);
      wall_last = now;
      PetscCall(PetscPrintf(comm, "step %6" PetscInt_FMT "  t %.4e / %.4e  dt %.3e  %s  %.3g ms/step  %s left\n",
                            step, (double)t, (double)o.ctx.t_final, (double)dt, line.c_str(),
                            1e3 * per_step, format_duration(left).c_str()));
    }
  }
  // A run cut short by -max_steps (a batch job's share) leaves a checkpoint to continue from.
  if (o.max_steps > 0 && step >= o.max_steps && o.checkpoint_interval > 0 && checkpoint_step != step)
    PetscCall(save(comm, o, *scene, state));
  if (o.output_interval == 0 || snapshot == 1) PetscCall(scene->write_snapshot(snapshot++, t));
  PetscCall(scene->finish(t));
  PetscCall(series.close());
  PetscCall(PetscPrintf(comm, "Done: %" PetscInt_FMT " steps to t = %g s in %s; outputs in %s\n",
                        step, (double)t, format_duration(MPI_Wtime() - wall_start).c_str(),
                        o.ctx.output_dir.c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::scene
