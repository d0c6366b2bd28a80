# The frond program as a user runs it: exit codes, one-line errors, files written or not.
set(FROND_BIN $<TARGET_FILE:frond>)
set(CLI_DIR ${CMAKE_CURRENT_LIST_DIR})

add_test(NAME cli.render_writes_frames COMMAND ${CLI_DIR}/render_ok.sh ${FROND_BIN})
add_test(NAME cli.help_describes_every_flag COMMAND ${CLI_DIR}/help_ok.sh ${FROND_BIN})
add_test(NAME cli.bench_writes_every_documented_key COMMAND ${CLI_DIR}/bench_ok.sh ${FROND_BIN})

# name, exit code, text stderr must contain, then the arguments.
function(frond_bad_input name code text)
  add_test(NAME cli.bad_input.${name}
           COMMAND ${CLI_DIR}/expect_error.sh ${FROND_BIN} ${code} ${text} -- ${ARGN})
endfunction()
frond_bad_input(missing_scene 2 "no-such-scene.json" render --scene @WORK@/no-such-scene.json)
frond_bad_input(malformed_json 2 "malformed JSON" render --scene ${CLI_DIR}/data/malformed.json)
frond_bad_input(scene_wrong_type 2 "plant.leaves" render --scene ${CLI_DIR}/data/wrong_type.json)
frond_bad_input(scene_unknown_key 2 "render.heigth" render --scene ${CLI_DIR}/data/unknown_key.json)
frond_bad_input(scene_negative 2 "plant.stem_height" render --scene ${CLI_DIR}/data/negative.json)
frond_bad_input(frames_zero 2 "--frames" render --frames 0)
frond_bad_input(frames_negative 2 "--frames" render --frames -1)
frond_bad_input(size_zero 2 "--size 0x0" render --size 0x0)
frond_bad_input(size_absurd 2 "--size 100000x100000" render --size 100000x100000)
frond_bad_input(size_garbled 2 "--size 12by3" render --size 12by3)
frond_bad_input(segments_zero 2 "--segments" render --segments 0)
frond_bad_input(fps_nan 2 "--fps" render --fps nan)
frond_bad_input(unknown_flag 2 "--bogus" render --bogus)
frond_bad_input(unknown_skinning 2 "--skinning" render --skinning gpux)

get_property(cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${cli_tests} PROPERTIES LABELS cli ENVIRONMENT FROND_VALIDATION=1)
