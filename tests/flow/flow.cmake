# eikomesh — CTest registration of the ball-valve flow test (issue #6), included by CMakeLists.txt.
# SPDX-License-Identifier: AGPL-3.0-or-later
# Registered always: run_flow.sh finds OpenFOAM itself (its bashrc) and exits 77 (skipped) when it is
# missing on a user's machine; in CI (CI=true) a missing OpenFOAM is a failure.
add_test(NAME flow_ball_valve
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/flow/run_flow.sh ${CMAKE_CURRENT_SOURCE_DIR}/data/ball_valve.stl)
set_tests_properties(flow_ball_valve PROPERTIES
  ENVIRONMENT "EIKOMESH=$<TARGET_FILE:eikomesh>;EIKO_MESH_ARGS=--layers 3 --no-layers inlet,outlet"
  LABELS "integration;flow" TIMEOUT 900 SKIP_RETURN_CODE 77)
