# frond view, the interactive viewer, as CI can run it: under Xvfb (xvfb-run, installed by
# tools/setup), where Vulkan is lavapipe presenting through VK_KHR_xcb_surface, with the
# validation layer on. The screenshot check is Python's standard library (png_check.py).
set(FROND_BIN $<TARGET_FILE:frond>)
set(VIEW_DIR ${CMAKE_CURRENT_LIST_DIR})

add_test(NAME view.runs_resizes_and_screenshots
         COMMAND ${VIEW_DIR}/view_ok.sh ${FROND_BIN} 800x600)
add_test(NAME view.cpu_skinning_field_window_grows
         COMMAND ${VIEW_DIR}/view_ok.sh ${FROND_BIN} 1024x640 --skinning cpu --plants 9 --size 640x360)
add_test(NAME view.model_field_from_gltf
         COMMAND ${VIEW_DIR}/view_ok.sh ${FROND_BIN} 800x600 --plants 4 --press-at 30 =
                 --model ${PROJECT_SOURCE_DIR}/tests/data/external/kenney_tree_detailed_fall/tree_detailed_fall.glb)
add_test(NAME view.grammar_field_grows
         COMMAND ${VIEW_DIR}/view_ok.sh ${FROND_BIN} 800x600 --plants 2 --press-at 30 =
                 --model ${PROJECT_SOURCE_DIR}/tests/cli/data/grammar/bush.lsys)
add_test(NAME view.keys_drive_wind_field_and_pause COMMAND ${VIEW_DIR}/keys_ok.sh ${FROND_BIN})
add_test(NAME view.sim_gpu_keys_switch_paths COMMAND ${VIEW_DIR}/sim_gpu_ok.sh ${FROND_BIN})
add_test(NAME view.no_display_exits_2_in_one_line COMMAND ${VIEW_DIR}/no_display.sh ${FROND_BIN})
add_test(NAME view.sphere_and_rain_keys COMMAND ${VIEW_DIR}/forces_ok.sh ${FROND_BIN})
add_test(NAME view.fly_mode COMMAND ${VIEW_DIR}/fly_ok.sh ${FROND_BIN})
add_test(NAME view.shadow_and_wind_arrow_keys
         COMMAND ${VIEW_DIR}/shadow_arrows_ok.sh ${FROND_BIN} ${PROJECT_SOURCE_DIR}/scenes/hills.json)
add_test(NAME view.screenshot_refuses_hostile_outputs COMMAND ${VIEW_DIR}/screenshot_refused.sh ${FROND_BIN})

set_tests_properties(view.runs_resizes_and_screenshots view.cpu_skinning_field_window_grows
                     view.model_field_from_gltf view.grammar_field_grows
                     view.keys_drive_wind_field_and_pause view.sim_gpu_keys_switch_paths
                     view.no_display_exits_2_in_one_line view.sphere_and_rain_keys
                     view.screenshot_refuses_hostile_outputs view.shadow_and_wind_arrow_keys
                     PROPERTIES LABELS view ENVIRONMENT FROND_VALIDATION=1 TIMEOUT 180)
