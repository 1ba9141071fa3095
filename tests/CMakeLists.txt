find_package(GTest REQUIRED)
include(GoogleTest)

# Core tests (label "core"; the Runner/ring tests also carry "tsan").
include(core_tests.cmake)

if(SIGHTLINE_WITH_DDS)
  add_subdirectory(dds)
  add_subdirectory(interop)
endif()
if(SIGHTLINE_WITH_GUI)
  add_subdirectory(gui)
endif()
# Every `sh session` block of the README and docs/ runs as written and does what its comments
# say (scripts/doc_sessions.py). Needs every tool the sessions call: a DDS and GUI build.
if(SIGHTLINE_WITH_DDS AND SIGHTLINE_WITH_GUI)
  find_program(PYTHON3 python3 REQUIRED)
  file(GLOB _doc_pages ${PROJECT_SOURCE_DIR}/docs/*.md)
  add_test(NAME docs.sessions
    COMMAND ${PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/doc_sessions.py --bin $<TARGET_FILE_DIR:sightline-sim>
            --repo ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/README.md ${_doc_pages})
  set_tests_properties(docs.sessions PROPERTIES LABELS "docs;dds;e2e" TIMEOUT 600)
  # The exit-code tables of docs/cli.md are the ones each executable's --help prints.
  add_test(NAME docs.exit_codes
    COMMAND ${PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/doc_exit_codes.py --bin $<TARGET_FILE_DIR:sightline-sim>
            ${PROJECT_SOURCE_DIR}/docs/cli.md)
  set_tests_properties(docs.exit_codes PROPERTIES LABELS "docs" TIMEOUT 60)
endif()
# The README's dependency table is scripts/packages.txt, package for package.
find_program(PYTHON3_FOR_DOCS python3 REQUIRED)
add_test(NAME docs.dependency_table
  COMMAND ${PYTHON3_FOR_DOCS} ${PROJECT_SOURCE_DIR}/scripts/doc_packages.py ${PROJECT_SOURCE_DIR}/README.md
          ${PROJECT_SOURCE_DIR}/scripts/packages.txt)
set_tests_properties(docs.dependency_table PROPERTIES LABELS "docs" TIMEOUT 30)
# Every relative link (and its #anchor), every repository path in backticks and every document
# the docs cite resolves inside the repository (scripts/doc_links.py).
add_test(NAME docs.links COMMAND ${PYTHON3_FOR_DOCS} ${PROJECT_SOURCE_DIR}/scripts/doc_links.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.links PROPERTIES LABELS "docs" TIMEOUT 30)
if(SIGHTLINE_FUZZ)
  add_subdirectory(fuzz)
endif()
