# Integration tests with the real tools (OpenFOAM checkMesh / gmshToFoam, meshio, gmsh, eikomesh check):
# tests/integration/mesh_tools.py, one CTest test per mode, label "integration". Exit 77 = skipped
# (tool or sample data missing locally; in CI, CI=true turns that into a failure).
# SPDX-License-Identifier: AGPL-3.0-or-later
find_program(EIKO_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT EIKO_PYTHON3)
  find_program(EIKO_PYTHON3 NAMES python3)
endif()
if(EIKO_PYTHON3 AND EIKO_BUILD_BENCHMARKS) # core_fill is a benchmarks/ target
  foreach(mode foam-core foam-layers foam-external foam-gmsh foam-cad meshio vtk gmsh check-cli)
    add_test(NAME integration_${mode}
             COMMAND ${EIKO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/integration/mesh_tools.py ${mode}
                     --eikomesh $<TARGET_FILE:eikomesh> --core-fill $<TARGET_FILE:core_fill>
                     --data ${EIKO_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR}/integration/${mode})
    set_tests_properties(integration_${mode} PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 900)
  endforeach()
endif()
