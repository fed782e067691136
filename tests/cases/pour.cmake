# The pour scene (src/scene/pour.cpp), kept short: a smaller box than the peer's (L = 0.11 m,
# N = 2400 spheres: the same insertion density as in.settle's 10,000 in 0.20 m, a bed 17 d
# deep) for the packing-fraction check, and a small pour of blocky and elongated clumps. The
# full-size runs are the benchmark (tests/benchmarks/pour_benchmark.py).
set(TALUS_DIR ${CMAKE_SOURCE_DIR})
talus_add_case(NAME pour_spheres
               ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts -pour_count 2400
                    -pour_width 0.11
               CHECK "PourCheck.MonodisperseBulkPackingFraction"
               LABELS verification TIMEOUT 300)
talus_add_case(NAME pour_clumps
               ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts -pour_count 250
                    -pour_width 0.15 -pour_height 0.40 -dem_size_diameters 0.015
                    -dem_shapes ${TALUS_DIR}/cases/shapes/blocky.shape,${TALUS_DIR}/cases/shapes/elongated.shape
                    -t_final 0.5 -pour_settle_time 0.4
               CHECK "PourCheck.ClumpsSettle"
               LABELS verification TIMEOUT 300)
# A feed of two size classes through an inlet box near the lid and an outlet over the floor
# (tests/verification/pour_check.cpp, FeedAndOutletAccountForEveryBody); about 2 s.
talus_add_case(NAME pour_feed_outlet
               ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts -pour_count 100
                    -pour_width 0.06 -pour_height 0.2 -dem_size_diameters 0.006,0.01
                    -dem_size_mass_fractions 0.5,0.5 -dem_feed_rate 500
                    -dem_feed_box -0.02,-0.02,0.15,0.02,0.02,0.185
                    -dem_outlet_boxes -0.03,-0.03,0,0.03,0.03,0.012 -dem_transport_interval 0.05
                    -t_final 0.3 -pour_settle_time 0.25 -progress_interval 100000
               CHECK "PourCheck.FeedAndOutletAccountForEveryBody"
               LABELS verification)
# A bed frozen below 30 mm at t = 0.15 s while the pour goes on (FrozenBedHoldsStill); 2 s.
talus_add_case(NAME pour_frozen_bed
               ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts -pour_count 300
                    -pour_width 0.08 -pour_height 0.2 -t_final 0.3 -pour_settle_time 0.25
                    -dem_freeze_below 0.03 -dem_freeze_time 0.15 -output_interval 0.05
                    -progress_interval 100000
               CHECK "PourCheck.FrozenBedHoldsStill"
               LABELS verification)
# A heavily damped frictional bed (e = 0.05, mu = 0.6: the grains of the Couette paper 004)
# poured for 0.2 s and left for 1.4 s comes to rest (DampedFrictionalBedComesToRest; at
# 5e-5 s, below its tangential dashpot's limit of 5.4e-5 s at 6.3 m/s); 4 s.
talus_add_case(NAME pour_damped_bed
               ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts -pour_count 300
                    -pour_width 0.05 -pour_settle_time 0.2 -t_final 1.6 -dem_friction 0.6
                    -dem_restitution 0.05 -progress_interval 100000
               CHECK "PourCheck.DampedFrictionalBedComesToRest"
               LABELS verification)
talus_add_failure_test(NAME pour_overfull
                       ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts -pour_count 5000
                            -pour_width 0.05 -dem_insert_max_attempts 5
                       MESSAGE "bodies fit at random into the insertion region")
talus_add_failure_test(NAME pour_bad_fractions
                       ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts
                            -dem_size_diameters 0.01,0.02 -dem_size_mass_fractions 0.5,0.4
                       MESSAGE "add up to 0.9, not 1")
talus_add_failure_test(NAME pour_bad_shape_file
                       ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts
                            -dem_shapes ${TALUS_DIR}/tests/cases/data/bad_radius.shape
                       MESSAGE "bad_radius.shape, line 3: the sphere radius must be > 0")
