# GUI tests (label "gui"), on Mesa llvmpipe through EGL surfaceless; the windowed smoke test
# needs xvfb-run (packages xvfb, xauth). Regenerate the goldens after checking the actual images
# by eye:  SIGHTLINE_UPDATE_GOLDENS=1 ctest -L gui -R golden
set(gui_out ${CMAKE_CURRENT_BINARY_DIR}/actual)
set(golden_dir ${CMAKE_CURRENT_SOURCE_DIR}/golden)

# Unit tests without GL: the UI-to-command seam, links, history.
add_executable(gui_unit_tests test_controls.cpp)
target_link_libraries(gui_unit_tests PRIVATE sightline_gui GTest::gtest_main sightline_warnings)
gtest_discover_tests(gui_unit_tests TEST_PREFIX "gui." PROPERTIES LABELS "gui" DISCOVERY_TIMEOUT 30)

# The GUI/Runner hand-off; meaningful under -DSIGHTLINE_SANITIZE=thread.
add_executable(gui_handoff_tests test_handoff.cpp)
target_link_libraries(gui_handoff_tests PRIVATE sightline_gui GTest::gtest_main sightline_warnings)
# (A plain add_test: gtest_discover_tests loses the second entry of a LABELS list.)
add_test(NAME gui.GuiRunnerHandoff.ReadsSnapshotAndRingWhileTheSimRuns COMMAND gui_handoff_tests)
set_tests_properties(gui.GuiRunnerHandoff.ReadsSnapshotAndRingWhileTheSimRuns PROPERTIES LABELS "gui;tsan" TIMEOUT 120)

# Semantic pixel checks on headless renders.
add_executable(gui_render_tests test_render.cpp)
target_link_libraries(gui_render_tests PRIVATE sightline_gui GTest::gtest_main sightline_warnings)
target_compile_definitions(gui_render_tests PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(render_props LABELS gui TIMEOUT 120)
if(SIGHTLINE_SANITIZE MATCHES "thread")
  # llvmpipe's rasterizer threads synchronise in uninstrumented code; TSan then flags driver
  # internals when GL objects are deleted. Single-threaded llvmpipe keeps these runs clean.
  list(APPEND render_props ENVIRONMENT LP_NUM_THREADS=0)
endif()
gtest_discover_tests(gui_render_tests TEST_PREFIX "gui." DISCOVERY_TIMEOUT 30 PROPERTIES ${render_props})

add_executable(gui_image_compare image_compare.cpp)
target_link_libraries(gui_image_compare PRIVATE sightline_gui sightline_warnings)

# Golden images: NAME and arguments (| separates them), 640x360.
set(golden_tolerance 24)     # per channel, 0-255
set(golden_fraction 0.003)   # allowed fraction of differing pixels
function(sightline_golden name args)
  add_test(NAME gui.golden.${name}
           COMMAND ${CMAKE_COMMAND} -DSIGHTLINE=$<TARGET_FILE:sightline> -DCOMPARE=$<TARGET_FILE:gui_image_compare>
                   -DNAME=${name} -DGOLDEN_DIR=${golden_dir} -DOUT_DIR=${gui_out} "-DARGS=${args}"
                   -DTOLERANCE=${golden_tolerance} -DFRACTION=${golden_fraction}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.cmake)
  set_tests_properties(gui.golden.${name} PROPERTIES LABELS "gui" TIMEOUT 60)
endfunction()
sightline_golden(orbit_t0.5 "--size|640x360|--scenario|orbit|--frames|30")
sightline_golden(orbit_t1.5 "--size|640x360|--scenario|orbit|--frames|90")
sightline_golden(orbit_t4 "--size|640x360|--scenario|orbit|--frames|240")
sightline_golden(vertical_kick_kz5_t1 "--size|640x360|--scenario|vertical-kick|--law|vnhc|--k-z|5|--frames|60")
sightline_golden(yaw_offset_t4 "--size|640x360|--scenario|yaw-offset|--frames|240")
sightline_golden(collision_banner "--size|640x360|--scenario|${PROJECT_SOURCE_DIR}/scenarios/collision.yaml|--frames|90")

add_test(NAME gui.determinism
         COMMAND ${CMAKE_COMMAND} -DSIGHTLINE=$<TARGET_FILE:sightline> -DOUT_DIR=${gui_out}
                 "-DARGS=--size|800x450|--scenario|vertical-kick|--k-z|5|--k-yaw|1|--frames|45"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism_test.cmake)
# Bug: the collision_banner golden showed the checkout's absolute path. The same scenario file
# in another directory must give the same bytes.
configure_file(${PROJECT_SOURCE_DIR}/scenarios/collision.yaml ${CMAKE_CURRENT_BINARY_DIR}/elsewhere/a/b/collision.yaml COPYONLY)
add_test(NAME gui.image_does_not_depend_on_the_checkout_path
         COMMAND ${CMAKE_COMMAND} -DSIGHTLINE=$<TARGET_FILE:sightline> -DOUT_DIR=${gui_out} -DTAG=checkout_path
                 "-DARGS=--size|640x360|--scenario|${PROJECT_SOURCE_DIR}/scenarios/collision.yaml|--frames|90"
                 "-DARGS2=--size|640x360|--scenario|${CMAKE_CURRENT_BINARY_DIR}/elsewhere/a/b/collision.yaml|--frames|90"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism_test.cmake)
set_tests_properties(gui.determinism gui.image_does_not_depend_on_the_checkout_path PROPERTIES LABELS "gui" TIMEOUT 60)

# Headless without --screenshot writes ./sightline.png and says where.
add_test(NAME gui.headless_default_screenshot
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:sightline>|--headless|--frames|3|--size|320x180"
                 -DEXPECT_RC=0 -DWORKDIR=${gui_out}/default -DEXPECT_FILE=${gui_out}/default/sightline.png
                 "-DEXPECT_OUTPUT=wrote screenshot .*sightline.png"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
# Bad arguments: exit 2 with a message naming the flag.
add_test(NAME gui.bad_size
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:sightline>|--headless|--size|10x10" -DEXPECT_RC=2
                 "-DEXPECT_OUTPUT=--size" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
add_test(NAME gui.bad_gain
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:sightline>|--headless|--k-z|-1" -DEXPECT_RC=2
                 "-DEXPECT_OUTPUT=k_z" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
# Without DISPLAY the GUI says so and renders headless (EGL), no --headless needed.
add_test(NAME gui.no_display_goes_headless
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${CMAKE_COMMAND}|-E|env|--unset=DISPLAY|--unset=WAYLAND_DISPLAY|$<TARGET_FILE:sightline>|--frames|3|--size|320x180|--screenshot|${gui_out}/nodisplay.png"
                 -DEXPECT_RC=0 -DEXPECT_FILE=${gui_out}/nodisplay.png "-DEXPECT_OUTPUT=no DISPLAY; rendering headless"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
add_test(NAME gui.connect_bad_domain
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:sightline>|--headless|--connect|--domain|300" -DEXPECT_RC=2
                 "-DEXPECT_OUTPUT=--domain" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
set_tests_properties(gui.headless_default_screenshot gui.bad_size gui.bad_gain gui.no_display_goes_headless
                     gui.connect_bad_domain PROPERTIES LABELS "gui" TIMEOUT 60)

# Windowed smoke test under Xvfb: opens the GLFW window, renders, takes a screenshot, exits 0.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME gui.windowed_xvfb
           COMMAND ${CMAKE_COMMAND}
                   "-DCOMMAND=${XVFB_RUN}|-a|-s|-screen 0 1280x1024x24|$<TARGET_FILE:sightline>|--frames|20|--size|640x360|--screenshot|${gui_out}/windowed.png"
                   -DEXPECT_RC=0 -DEXPECT_FILE=${gui_out}/windowed.png "-DEXPECT_OUTPUT=wrote screenshot"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
  set_tests_properties(gui.windowed_xvfb PROPERTIES LABELS "gui" TIMEOUT 120)
else()
  message(WARNING "xvfb-run not found: the windowed GUI smoke test is skipped (apt-get install xvfb xauth)")
endif()

# --connect against an in-process sim over DDS (only when the DDS layer is built).
if(TARGET sightline_dds)
  add_executable(gui_remote_tests test_remote.cpp)
  target_link_libraries(gui_remote_tests PRIVATE sightline_gui sightline_dds GTest::gtest_main sightline_warnings)
  add_test(NAME gui.RemoteLink COMMAND gui_remote_tests)
  set_tests_properties(gui.RemoteLink PROPERTIES LABELS "gui;dds" TIMEOUT 120)
  # --connect from the command line, with no sim on the domain: waits, renders, exits 0. Domain
  # 231 stays empty: the per-process test domains are drawn from [10, 230).
  add_test(NAME gui.connect_without_a_sim
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:sightline>|--headless|--connect|--domain|231|--vehicle-id|nobody|--frames|5|--size|320x180|--screenshot|${gui_out}/connect.png"
                   -DEXPECT_RC=0 -DEXPECT_FILE=${gui_out}/connect.png "-DEXPECT_OUTPUT=wrote screenshot"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
  set_tests_properties(gui.connect_without_a_sim PROPERTIES LABELS "gui;dds" TIMEOUT 60)
endif()

# ThreadSanitizer builds: single-threaded llvmpipe for every GUI test that renders (see above).
if(SIGHTLINE_SANITIZE MATCHES "thread")
  get_property(gui_tests DIRECTORY PROPERTY TESTS)
  set_tests_properties(${gui_tests} PROPERTIES ENVIRONMENT LP_NUM_THREADS=0)
endif()

# docs/figures/ is what scripts/figures.sh makes from the current code (sightline-sim CSVs,
# Debian's python3-matplotlib), compared image by image like the goldens above.
add_test(NAME docs.figures_up_to_date
         COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/figures.sh
                 -DBUILD_DIR=${CMAKE_BINARY_DIR} -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/figures
                 -DFIGURES_DIR=${PROJECT_SOURCE_DIR}/docs/figures -DCOMPARE=$<TARGET_FILE:gui_image_compare>
                 -P ${PROJECT_SOURCE_DIR}/tests/docs/figures_test.cmake)
set_tests_properties(docs.figures_up_to_date PROPERTIES LABELS "docs" TIMEOUT 300)
