# eikomesh — CTest registration of the ball-valve flow test (issue #6). Include from
# tests/integration.cmake:  include(${CMAKE_CURRENT_SOURCE_DIR}/tests/flow/flow.cmake)
# SPDX-License-Identifier: AGPL-3.0-or-later
find_program(EIKO_SIMPLEFOAM simpleFoam)
if(EIKO_SIMPLEFOAM)
  add_test(NAME flow_ball_valve
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/flow/run_flow.sh ${CMAKE_CURRENT_SOURCE_DIR}/data/ball_valve.stl)
  set_tests_properties(flow_ball_valve PROPERTIES
    ENVIRONMENT "EIKOMESH=$<TARGET_FILE:eikomesh>;EIKO_MESH_ARGS=--layers 3 --no-layers inlet,outlet"
    LABELS "integration;flow" TIMEOUT 900 SKIP_RETURN_CODE 77)
else()
  message(STATUS "simpleFoam not found: the flow test (tests/flow) is not registered (apt-get install openfoam)")
endif()
