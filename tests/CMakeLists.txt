find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per layer; every tests/<layer>/*.cpp file joins it.
foreach(layer core api cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(sources)
    add_executable(test_${layer} ${sources})
    target_link_libraries(test_${layer} PRIVATE lass_api GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${layer} PRIVATE
      LASS_EXE="$<TARGET_FILE:lass>"
      LASS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      LASS_NESC_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/nesc/data")
    # NO_PRETTY_VALUES: a parameterised test is named by its instantiation's name generator alone.
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
  endif()
endforeach()
# The run archive's tests (tests/storage): real SQLite files in temporary folders.
file(GLOB storage_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/storage/*.cpp)
if(storage_test_sources)
  add_executable(test_storage ${storage_test_sources})
  target_link_libraries(test_storage PRIVATE lass_storage GTest::gtest_main)
  gtest_discover_tests(test_storage DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endif()
# The service's in-process units (tests/server/*.cpp; the rest of tests/server is pytest).
file(GLOB server_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*.cpp)
if(server_test_sources)
  add_executable(test_server ${server_test_sources})
  target_link_libraries(test_server PRIVATE lass_server GTest::gtest_main)
  gtest_discover_tests(test_server DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endif()
if(TARGET test_cli)
  add_dependencies(test_cli lass)
endif()

# The service tests (tests/server, pytest): they start the real build/lass serve on free ports
# with SQLite files in temporary folders. Debian's interpreter, where scripts/setup installs
# python3-pytest, -jsonschema, -websockets and -requests. pytest's exit status 5 ("no tests
# collected") is reported as skipped, not as a failure.
add_test(NAME server_api
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/server)
set_tests_properties(server_api PROPERTIES
  ENVIRONMENT "LASS_EXE=$<TARGET_FILE:lass>"
  SKIP_RETURN_CODE 5
  TIMEOUT 600)

# The docs against the data file and the binary (tests/docs, pytest): the generated tables of
# scripts/make_figures, docs/vehicle-data.md against data/vehicles/lass-161c.json and
# `lass vehicle`, and every name the binary knows (termination reasons, scenarios, sweep fields)
# against the names the docs give.
add_test(NAME docs
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/docs)
set_tests_properties(docs PROPERTIES
  ENVIRONMENT "LASS_EXE=$<TARGET_FILE:lass>"
  TIMEOUT 300)

# The dashboard's end-to-end test (web/tests/e2e.mjs): headless Debian chromium driven by
# playwright-core against the real build/lass serve and a real SQLite file; screenshots into
# the build folder. Serial: it times a live run and must not share two cores with pytest.
# Exit status 77 (no chromium, no web/node_modules or no web/dist bundle) is reported as skipped.
find_program(LASS_NODE node)
if(LASS_NODE)
  add_test(NAME dashboard_e2e COMMAND ${LASS_NODE} ${CMAKE_SOURCE_DIR}/web/tests/e2e.mjs)
  set_tests_properties(dashboard_e2e PROPERTIES
    ENVIRONMENT "LASS_EXE=$<TARGET_FILE:lass>;LASS_E2E_ARTIFACTS=${CMAKE_BINARY_DIR}/e2e-artifacts"
    SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE
    TIMEOUT 600)
endif()

# The Debian package (tests/packaging, pytest): `cpack -G DEB` into a scratch folder, its
# contents and control fields, the unit, and the unpacked lass serving from its installed layout.
# Normal build only (like the service suites): a sanitizer build is not what is shipped.
if(NOT LASS_SANITIZE)
  add_test(NAME packaging
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/packaging)
  set_tests_properties(packaging PROPERTIES
    ENVIRONMENT "LASS_BUILD_DIR=${CMAKE_BINARY_DIR}"
    LABELS packaging
    TIMEOUT 300)
endif()
