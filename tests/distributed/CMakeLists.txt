# Distributed runs (ctest label `mpi`): the particles-from-file and triaxial
# cases of this folder on 1, 2 and 4 ranks (oversubscribed) against the serial run, and a
# 2-rank checkpoint continued on 1 and 4 ranks (compare_runs.py says what
# "the same" means). Each takes a few seconds on an idle machine.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(CEMDEM_MPIRUN mpirun REQUIRED)

# TIMEOUT: a 4-rank test takes under a minute on 2 idle cores, but 4
# oversubscribed ranks that busy-poll fall 10x behind at a load of 10-14
# (other tests, builds): 300 s timed those out.
function(cemdem_mpi_test NAME CASE RANKS)
  add_test(NAME mpi_${NAME}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.py
                   $<TARGET_FILE:cemdem> ${CMAKE_CURRENT_SOURCE_DIR}/${CASE}.prm ${RANKS} ${ARGN})
  set_tests_properties(mpi_${NAME} PROPERTIES LABELS mpi TIMEOUT 900 PROCESSORS 2)
endfunction()

foreach(n 1 2 4)
  cemdem_mpi_test(periodic_${n} periodic_gas ${n})
endforeach()
foreach(n 2 4)
  cemdem_mpi_test(bonded_walls_${n} bonded_walls ${n})
  # Bonded pairs cross the subdomain cuts with their bond records.
  cemdem_mpi_test(bonded_migration_${n} bonded_drift ${n})
endforeach()
foreach(n 1 4)
  cemdem_mpi_test(restart_periodic_2_to_${n} periodic_gas ${n} --restart-from 2 --stop 150)
  cemdem_mpi_test(restart_bonded_2_to_${n} bonded_walls ${n} --restart-from 2 --stop 250)
endforeach()

# A triaxial cell on 1, 2 and 4 ranks (generation, consolidation, bonds and
# shear with bonds breaking), and a 2-rank checkpoint taken in the shear
# after STOP steps (between two history rows) continued on 1 and 4: the
# stacked walls, whose servos act
# on the platens' and rings' sums over every rank's contacts, and the FE
# sleeve, which every rank steps whole under the nodal forces of every rank's
# contacts.
function(cemdem_mpi_triaxial_tests NAME CASE STOP)
  foreach(n 1 2 4)
    cemdem_mpi_test(${NAME}_${n} ${CASE} ${n})
  endforeach()
  foreach(n 1 4)
    cemdem_mpi_test(restart_${NAME}_2_to_${n} ${CASE} ${n} --restart-from 2 --stop ${STOP})
  endforeach()
endfunction()
cemdem_mpi_triaxial_tests(triaxial triaxial_small 9050)
# A serial run's checkpoint, its grains sorted along the grid, continued on
# 2 ranks as on 1 (distributed/id_order.h).
cemdem_mpi_test(restart_sorted_serial_to_2 triaxial_small 2 --from-sorted-serial 9000)
# Checkpoints every 250 steps, at the serial run's steps (rank 0's whole
# state is assembled only for history rows, every 100).
cemdem_mpi_test(checkpoints_triaxial_2 triaxial_small 2 --set "Checkpoint/interval=250")
# The grains numbered by position (Triaxial/Specimen/grain numbering).
cemdem_mpi_test(triaxial_by_position_2 triaxial_small 2
                --set "Triaxial/Specimen/grain numbering=by position")
cemdem_mpi_triaxial_tests(triaxial_fe triaxial_fe_small 10550)
# The platens' servo unclamped from the first step of the consolidation,
# where the grains have just changed from their generation material to
# their own: the servo stiffness of every rank's contacts is taken with the
# materials of the step it is asked in, as a serial run takes it (with the
# materials of the contacts' step it was half the serial run's speed).
cemdem_mpi_test(triaxial_servo_unclamped_2 triaxial_small 2 --set "Triaxial/servo max speed=5")

# The bonds installed on the decomposed state (distributed/bond_installation.h):
# half of the candidates within a gap tolerance, with the bond radius
# calibrated on every rank's candidates, and R̄ = 0.4 min(Ra, Rb) on 70 % of
# them with the stiffness per bond (from every rank's D50); bond store
# indices in bond_events.csv.
foreach(n 2 4)
  cemdem_mpi_test(triaxial_fraction_${n} triaxial_fraction ${n})
  cemdem_mpi_test(triaxial_multiplier_${n} triaxial_multiplier ${n})
endforeach()

# The optional effects: at the bonds' installation on each rank's own bonds
# (cement contact stiffness, which changes the run: 1,264 bond failures
# instead of 359; the strength scatter, each bond taking the draw of its
# place among all new bonds), in the force loop with per-pair records that
# go with their pairs (cement friction, rolling resistance), and continued
# from a 2-rank checkpoint.
set(CEMDEM_EFFECTS_ON
    --set "Effects/cement contact stiffness/radius fraction=0.5"
    --set "Effects/bond strength scatter/coefficient of variation=0.5"
    --set "Effects/cement friction/friction increase=0.3"
    --set "Effects/rolling resistance/coefficient=0.2")
foreach(n 2 4)
  cemdem_mpi_test(triaxial_effects_${n} triaxial_small ${n} ${CEMDEM_EFFECTS_ON})
endforeach()
cemdem_mpi_test(restart_triaxial_effects_2_to_4 triaxial_small 4 --restart-from 2 --stop 9050
                ${CEMDEM_EFFECTS_ON})
cemdem_mpi_test(bonded_migration_effects_4 bonded_drift 4 ${CEMDEM_EFFECTS_ON})

# Shear-wave probes (distributed/probe_system.h): after the consolidation on
# bonds installed for the probe alone, and during the shear, each retuned to
# a wavelength; a frequency sweep; and a pulse so strong (20 m/s) that grains
# cross rebuilds and ranks and 747 bonds break within a probe, which the
# restore points must undo (each rank's part, its exchange, rank 0's whole
# state): vs.csv, the waveforms and every snapshot the serial run's bits.
foreach(n 2 4)
  cemdem_mpi_test(swave_${n} swave_small ${n})
endforeach()
# Stopped on 2 ranks between the probe after the consolidation and those of
# the shear, continued on 3: the whole series (vs.csv, every waveform).
cemdem_mpi_test(restart_swave_2_to_3 swave_small 3 --restart-from 2 --stop 7600)
cemdem_mpi_test(swave_sweep_3 swave_small 3
                --set "Triaxial/Shear wave probe/frequency sweep=250, 400")
cemdem_mpi_test(swave_breaking_4 swave_small 4 --set "Triaxial/Shear wave probe/amplitude=20"
                --set "Triaxial/Shear wave probe/wavelength over D50=0")
# A probe during the shear in the FE sleeve (replicated on every rank, its
# state in each rank's restore point).
cemdem_mpi_test(swave_fe_2 triaxial_fe_small 2
                --set "Triaxial/Stages/Stage 3/probe at axial strains=0.0015")
# The static shear beside the probes: the grips and the region chosen on
# rank 0's whole state, the grips' start heights on every rank.
cemdem_mpi_test(swave_static_2 swave_small 2 --set "Triaxial/Shear wave probe/static shear strain=1e-4"
                --set "Triaxial/Shear wave probe/static shear time=0.01")

# A probe that fails on rank 0's whole state (its receivers cannot be
# chosen) while the other ranks wait for its geometry: one error, the last
# good state kept, no rank left waiting.
add_test(NAME mpi_swave_error_2
         COMMAND ${CEMDEM_MPIRUN} --oversubscribe --allow-run-as-root -np 2 $<TARGET_FILE:cemdem>
                 run ${CMAKE_CURRENT_SOURCE_DIR}/swave_small.prm
                 --set "Triaxial/Shear wave probe/particles per receiver=1000"
                 -o ${CMAKE_CURRENT_BINARY_DIR}/swave_error -q)
set_tests_properties(mpi_swave_error_2 PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2
                     PASS_REGULAR_EXPRESSION
                     "error: shear-wave probe: too few particles for receiver 1; the last good state is in")

# A rank other than 0 that cannot write its ParaView piece (a file-size
# limit on rank 1 only; the TCP transport, since Open MPI's shared-memory one
# would hit the limit first): one error naming the rank, the file and the
# reason, the last good state kept (tests/regression/test_write_errors.cc
# for a serial run's files).
add_test(NAME mpi_piece_write_error_2
         COMMAND ${CEMDEM_MPIRUN} --oversubscribe --allow-run-as-root --mca btl self,tcp -np 2
                 ${CMAKE_CURRENT_SOURCE_DIR}/rank_file_limit.sh 1 20 $<TARGET_FILE:cemdem>
                 run ${CMAKE_CURRENT_SOURCE_DIR}/triaxial_small.prm
                 -o ${CMAKE_CURRENT_BINARY_DIR}/piece_write_error -q)
set_tests_properties(mpi_piece_write_error_2 PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2
                     PASS_REGULAR_EXPRESSION
                     "error: rank 1: cannot write [^ ]*particles_0/rank_0001.vtu: File too large; no checkpoint was written; the last good state is in")

# A run made unstable (walls 10^4 times stiffer than the grains, at the
# Rayleigh step: tests/regression/test_restart.cc) stops as the serial run
# does: one error from rank 0 naming the serial run's particle, the same
# failed step and last good state (compare_failure.py). Before, each rank
# stopped on its own: rank 1 could end the job before rank 0 had written.
foreach(n 2 4)
  add_test(NAME mpi_unstable_${n}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_failure.py
                   $<TARGET_FILE:cemdem> ${PROJECT_SOURCE_DIR}/tests/regression/restart_small_cc5.prm
                   ${n} --set "Wall material/shear modulus=2.9e13"
                   --set "Integration/time step safety factor=1")
  set_tests_properties(mpi_unstable_${n} PROPERTIES LABELS mpi TIMEOUT 900 PROCESSORS 2)
endforeach()

# Bond options rank 0 refuses while the other ranks wait for its choice
# (a cement content no bond narrower than its spheres holds): in the shear
# of a triaxial, the serial run's error and last good state (the grains of
# its last history row; the checkpoint it names may be an earlier one); at
# the set-up of a cemented packing, the serial run's one error and no abort.
add_test(NAME mpi_triaxial_bad_bonds_2
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_failure.py
                 $<TARGET_FILE:cemdem> ${CMAKE_CURRENT_SOURCE_DIR}/triaxial_small.prm 2
                 --older-checkpoint --set "Bonds/cement content=0.99"
                 --set "Bonds/bonded fraction=0.1")
set_tests_properties(mpi_triaxial_bad_bonds_2 PROPERTIES LABELS mpi TIMEOUT 900 PROCESSORS 2)
add_test(NAME mpi_file_bad_bonds_2
         COMMAND ${CEMDEM_MPIRUN} --oversubscribe --allow-run-as-root -np 2 $<TARGET_FILE:cemdem>
                 run ${CMAKE_CURRENT_SOURCE_DIR}/bonded_walls.prm
                 --set "Bonds/cement content=0.99" --set "Bonds/bonded fraction=0.1"
                 -o ${CMAKE_CURRENT_BINARY_DIR}/file_bad_bonds -q)
set_tests_properties(mpi_file_bad_bonds_2 PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2
                     PASS_REGULAR_EXPRESSION
                     "cemdem: error: cement content 9.9 needs bonds wider than the particles"
                     FAIL_REGULAR_EXPRESSION "MPI_ABORT|error \\(rank")

# The byte collectives in pieces (a whole state passes MPI's int counts at
# about 1.7 million bonded grains), on 3 ranks.
add_executable(test_communicator test_communicator.cc)
target_link_libraries(test_communicator PRIVATE cemdem_distributed cemdem_warnings)
target_include_directories(test_communicator PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME mpi_communicator_3
         COMMAND ${CEMDEM_MPIRUN} --oversubscribe --allow-run-as-root -np 3
                 $<TARGET_FILE:test_communicator>)
set_tests_properties(mpi_communicator_3 PROPERTIES LABELS mpi TIMEOUT 120 PROCESSORS 2)
add_test(NAME mpi_communicator_large_2
         COMMAND ${CEMDEM_MPIRUN} --oversubscribe --allow-run-as-root -np 2
                 $<TARGET_FILE:test_communicator> --large)
set_tests_properties(mpi_communicator_large_2 PROPERTIES LABELS "mpi;slow" TIMEOUT 600 PROCESSORS 2)

# The slabs on their own: no MPI.
cemdem_add_test(NAME test_decomposition SOURCES test_decomposition.cc LIBS cemdem_distributed)
# A serial checkpoint's grid-sorted state put in id order: no MPI either.
cemdem_add_test(NAME test_id_order SOURCES test_id_order.cc LIBS cemdem_distributed)

# SIGUSR1 to mpirun (the signal it forwards to every rank without ending the
# job) in the shear, just after the bonds are installed: exit 4 with a
# checkpoint, continued on one rank as the serial run; the stacked walls and
# the FE sleeve.
foreach(c triaxial_small triaxial_fe_small)
  cemdem_mpi_test(signal_${c}_2_to_1 ${c} 1 --restart-from 2 --signal-after "bonds on")
endforeach()
