# The frond program as a user runs it: exit codes, one-line errors, files written or not.
set(FROND_BIN $<TARGET_FILE:frond>)
set(CLI_DIR ${CMAKE_CURRENT_LIST_DIR})

add_test(NAME cli.render_writes_frames COMMAND ${CLI_DIR}/render_ok.sh ${FROND_BIN})
add_test(NAME cli.render_sim_gpu COMMAND ${CLI_DIR}/render_sim_gpu.sh ${FROND_BIN})
add_test(NAME cli.help_describes_every_flag COMMAND ${CLI_DIR}/help_ok.sh ${FROND_BIN})
add_test(NAME cli.bench_writes_every_documented_key COMMAND ${CLI_DIR}/bench_ok.sh ${FROND_BIN})
# tools/bundle: frond with its libraries and the validation layer, run from that folder alone.
add_test(NAME cli.bundle_runs_from_its_folder COMMAND ${CLI_DIR}/bundle_ok.sh ${PROJECT_SOURCE_DIR}/tools/bundle ${FROND_BIN})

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
frond_bad_input(unknown_sim 2 "--sim" render --sim bogus)
frond_bad_input(sim_gpu_cpu_skinning 2 "--skinning gpu" render --sim gpu --skinning cpu)
frond_bad_input(scene_sim_unknown 2 "motion.sim" render --scene ${CLI_DIR}/data/sim_unknown.json)
frond_bad_input(samples_three 2 "--samples" render --samples 3)
frond_bad_input(samples_zero 2 "--samples" render --samples 0)
frond_bad_input(samples_garbled 2 "--samples" render --samples four)
frond_bad_input(scene_samples_16 2 "render.samples" render --scene ${CLI_DIR}/data/samples_16.json)
frond_bad_input(lod_five 2 "--lod" render --lod 5)
frond_bad_input(lod_garbled 2 "--lod" render --lod medium)
frond_bad_input(lod_pixels_nan 2 "--lod-pixels" render --lod-pixels nan)
frond_bad_input(lod_pixels_zero 2 "--lod-pixels" render --lod-pixels 0)
frond_bad_input(cull_garbled 2 "--cull" render --cull yes)
frond_bad_input(scene_lod_medium 2 "render.lod" render --scene ${CLI_DIR}/data/lod_medium.json)
frond_bad_input(scene_cull_yes 2 "render.cull" render --scene ${CLI_DIR}/data/cull_yes.json)
frond_bad_input(shadows_garbled 2 "--shadows" render --shadows yes)
frond_bad_input(bench_shadows_garbled 2 "--shadows" bench --shadows 1)
frond_bad_input(scene_shadows_string 2 "render.shadows" render --scene ${CLI_DIR}/data/shadows_on_string.json)
frond_bad_input(scene_lod_pixels_negative 2 "render.lod_pixels" render --scene ${CLI_DIR}/data/lod_pixels_negative.json)
# Pushes, spheres and rain (issue 10).
frond_bad_input(push_t1_before_t0 2 "T1 (1) must be after T0 (2)" render --push 2,1,0,0.25,0,1,0,0)
frond_bad_input(sphere_radius_negative 2 "R must be a radius" render --sphere 0,-1,0.25,0,1,1,0.25,0,-0.1)
frond_bad_input(rain_negative 2 "--rain" render --rain -1)
frond_bad_input(scene_push_t1_before_t0 2 "pushes[0].t1" render --scene ${CLI_DIR}/data/push_t1_before_t0.json)
frond_bad_input(scene_rain_negative 2 "rain.rate" render --scene ${CLI_DIR}/data/rain_negative.json)
# A field's layout and a scatter's spacing (issue 20). JSON has no NaN (1e999 is malformed JSON).
frond_bad_input(scene_field_layout_unknown 2 "field.layout" render --scene ${CLI_DIR}/data/field_layout_unknown.json)
frond_bad_input(scene_field_spacing_zero 2 "field.spacing" render --scene ${CLI_DIR}/data/field_spacing_zero.json)
frond_bad_input(scene_field_spacing_negative 2 "field.spacing" render --scene ${CLI_DIR}/data/field_spacing_negative.json)
frond_bad_input(scene_ground_octaves_zero 2 "ground.octaves" render --scene ${CLI_DIR}/data/ground_octaves_zero.json)
frond_bad_input(scene_ground_roughness_2 2 "ground.roughness" render --scene ${CLI_DIR}/data/ground_roughness_2.json)
frond_bad_input(scene_ground_size_negative 2 "ground.size" render --scene ${CLI_DIR}/data/ground_size_negative.json)
frond_bad_input(scene_ground_unknown_key 2 "ground.heigth" render --scene ${CLI_DIR}/data/ground_unknown_key.json)
frond_bad_input(scene_ground_heightmap_missing 2 "no-such-map.png: cannot read heightmap: no such file" render --scene ${CLI_DIR}/data/ground_heightmap_missing.json)
frond_bad_input(scene_ground_heightmap_corrupt 2 "malformed.json: heightmap: not a PNG" render --scene ${CLI_DIR}/data/ground_heightmap_corrupt.json)
frond_bad_input(scene_ground_heightmap_tiny 2 "1 x 1 pixels" render --scene ${CLI_DIR}/data/ground_heightmap_tiny.json)
frond_bad_input(scene_ground_heightmap_number 2 "ground.heightmap: expected a path" render --scene ${CLI_DIR}/data/ground_heightmap_number.json)
# wind.field (issue 20 part 3): each refusal names wind.field.key and the value.
frond_bad_input(scene_wind_field_scale_zero 2 "wind.field.scale: expected a number in [0.001, 10000], got 0" render --scene ${CLI_DIR}/data/wind_field_scale_zero.json)
frond_bad_input(scene_wind_field_speed_negative 2 "wind.field.speed: expected a number in [0.001, 1000], got -2" render --scene ${CLI_DIR}/data/wind_field_speed_negative.json)
frond_bad_input(scene_wind_field_turbulence_high 2 "wind.field.turbulence: expected a number in [0, 1], got 1.5" render --scene ${CLI_DIR}/data/wind_field_turbulence_high.json)
frond_bad_input(scene_wind_field_gust_speed_zero 2 "wind.field.gusts.speed: expected a number in [0.001, 1000], got 0" render --scene ${CLI_DIR}/data/wind_field_gust_speed_zero.json)
frond_bad_input(scene_wind_field_gust_too_wide 2 "wind.field.gusts.width: expected at most gusts.spacing (2 m), got 3" render --scene ${CLI_DIR}/data/wind_field_gust_too_wide.json)
frond_bad_input(scene_wind_field_with_gust 2 "wind.gust: not with wind.field" render --scene ${CLI_DIR}/data/wind_field_with_gust.json)
# field.species (issue 20 part 2): each refusal names field.species[i].key and the value.
frond_bad_input(scene_species_weights_zero 2 "field.species[*].weight: the weights must sum to more than 0, got 0, 0" render --scene ${CLI_DIR}/data/species_weights_zero.json)
frond_bad_input(scene_species_weight_negative 2 "field.species[0].weight: expected a number in [0, 1e+06], got -1" render --scene ${CLI_DIR}/data/species_weight_negative.json)
frond_bad_input(scene_species_spacing_zero 2 "field.species[1].spacing: expected the least distance" render --scene ${CLI_DIR}/data/species_spacing_zero.json)
frond_bad_input(scene_species_spacing_negative 2 "got -0.2" render --scene ${CLI_DIR}/data/species_spacing_negative.json)
frond_bad_input(scene_species_model_missing 2 "field.species[1].model.file: no such file:" render --scene ${CLI_DIR}/data/species_model_missing.json)
# A species file that exists but cannot be read: every command that builds the field says so
# (bench read it only when building, outside its error path, and aborted).
frond_bad_input(scene_species_model_corrupt_render 2 "field.species[1].model.file: " render --scene ${CLI_DIR}/data/species_model_corrupt.json)
add_test(NAME cli.bad_input.scene_species_model_corrupt_bench
         COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} 2 "field.species[1].model.file: " --
                 bench --paths motion --frames 2 --json @OUT@/bench.json --scene ${CLI_DIR}/data/species_model_corrupt.json)
frond_bad_input(scene_species_scale_backwards 2 "field.species[0].scale: expected [lo, hi] with 0 < lo <= hi <= 100, got [1.2,0.8]" render --scene ${CLI_DIR}/data/species_scale_backwards.json)
frond_bad_input(scene_species_scale_zero 2 "field.species[0].scale: expected [lo, hi] with 0 < lo" render --scene ${CLI_DIR}/data/species_scale_zero.json)
frond_bad_input(scene_species_on_grid 2 "field.layout: field.species mixes a scatter only" render --scene ${CLI_DIR}/data/species_on_grid.json)
frond_bad_input(scene_species_field_variants 2 "field.variants: field.species sets each species' own variants" render --scene ${CLI_DIR}/data/species_field_variants.json)
frond_bad_input(scene_species_with_model 2 "mixes species (field.species), each with its own plant" render --scene ${CLI_DIR}/data/species_mixed.json --model ${PROJECT_SOURCE_DIR}/plants/herb.lsys)
frond_bad_input(scene_field_density_missing 2 "no-such-density.png: cannot read density map: no such file" render --scene ${CLI_DIR}/data/density_missing.json)
frond_bad_input(scene_field_density_corrupt 2 "malformed.json: density map: not a PNG" render --scene ${CLI_DIR}/data/density_corrupt.json)
frond_bad_input(scene_field_density_black 2 "black everywhere" render --scene ${CLI_DIR}/data/density_black.json)
frond_bad_input(scene_field_density_on_grid 2 "field.density: limits a scatter only" render --scene ${CLI_DIR}/data/density_on_grid.json)
frond_bad_input(scene_field_slope_max_negative 2 "field.slope_max_degrees: expected a number in [0, 90]" render --scene ${CLI_DIR}/data/slope_max_negative.json)
frond_bad_input(scene_field_slope_max_95 2 "field.slope_max_degrees: expected a number in [0, 90]" render --scene ${CLI_DIR}/data/slope_max_95.json)
frond_bad_input(scene_field_slope_max_no_ground 2 "field.slope_max_degrees: limits plants on a ground" render --scene ${CLI_DIR}/data/slope_max_no_ground.json)
frond_bad_input(scene_field_height_range_backwards 2 "field.height_range: lo must not be above hi" render --scene ${CLI_DIR}/data/height_range_backwards.json)
frond_bad_input(scene_field_height_range_one 2 "field.height_range: expected [lo, hi]" render --scene ${CLI_DIR}/data/height_range_one.json)


# frond trace (the motion model without rendering) and the paper's figure scenes.
add_test(NAME cli.trace_csv_format COMMAND ${CLI_DIR}/trace_csv_ok.sh ${FROND_BIN})
add_test(NAME cli.trace_same_seed_same_bytes COMMAND ${CLI_DIR}/trace_seed.sh ${FROND_BIN})
add_test(NAME cli.trace_svg_plot COMMAND ${CLI_DIR}/trace_svg_ok.sh ${FROND_BIN})
add_test(NAME cli.trace_probe COMMAND ${CLI_DIR}/trace_probe_ok.sh ${FROND_BIN})
add_test(NAME cli.trace_simd COMMAND ${CLI_DIR}/trace_simd.sh ${FROND_BIN})
add_test(NAME cli.scenes_load COMMAND ${CLI_DIR}/scenes_load.sh ${FROND_BIN} ${PROJECT_SOURCE_DIR}/scenes)
add_test(NAME cli.render_draws_spheres_and_rain COMMAND ${CLI_DIR}/render_forces_ok.sh ${FROND_BIN})

# As frond_bad_input, for trace: the CSV and SVG go to @OUT@, which must stay empty.
function(frond_trace_bad_input name code text)
  add_test(NAME cli.trace_bad_input.${name}
           COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} ${code} ${text} -- trace ${ARGN}
                   --csv @OUT@/trace.csv --svg @OUT@/trace.svg)
endfunction()
frond_trace_bad_input(dt_zero 2 "--dt" --dt 0)
frond_trace_bad_input(sim_gpu_without_device 1 "--sim gpu: no usable Vulkan device" --sim gpu --device no-such-device)
frond_trace_bad_input(dt_negative 2 "--dt" --dt -1)
frond_trace_bad_input(dt_nan 2 "--dt" --dt nan)
frond_trace_bad_input(dt_too_large 2 "--dt" --dt 0.1)
frond_trace_bad_input(seconds_negative 2 "--seconds" --seconds -1)
frond_trace_bad_input(seconds_absurd 2 "--seconds" --seconds 1e9)
frond_trace_bad_input(too_many_steps 2 "steps" --seconds 3600 --dt 0.0001)
frond_trace_bad_input(probe_unknown 2 "--probe" --probe leaf-tip9)
frond_trace_bad_input(probe_out_of_range 2 "--probe" --probe 100000)
frond_trace_bad_input(plant_beyond_field 2 "--plant: the field has 4 plant(s), 0 to 3" --plants 4 --plant 4)
frond_trace_bad_input(plant_negative 2 "--plant" --plant -1)
frond_trace_bad_input(plant_with_sim_gpu 2 "--plant with --sim gpu" --plants 4 --plant 1 --sim gpu)
frond_trace_bad_input(wind_garbled 2 "--wind 1,x" --wind 1,x)
frond_trace_bad_input(wind_two_values 2 "--wind 1,0" --wind 1,0)
frond_trace_bad_input(wind_nan 2 "--wind nan,0,0" --wind nan,0,0)
frond_trace_bad_input(missing_scene 2 "no-such-scene.json" --scene @WORK@/no-such-scene.json)
frond_trace_bad_input(scene_negative_rigidity 2 "motion.leaf.rigidity[1]"
                      --scene ${CLI_DIR}/data/negative_rigidity.json)
frond_trace_bad_input(scene_bad_ramp 2 "wind.ramp_seconds" --scene ${CLI_DIR}/data/bad_ramp.json)
frond_trace_bad_input(push_short 2 "--push 1,2,3: expected T0,T1,X,Y,Z,FX,FY,FZ" --push 1,2,3)
frond_trace_bad_input(push_t1_before_t0 2 "T1 (1) must be after T0 (2)" --push 2,1,0,0.25,0,1,0,0)
frond_trace_bad_input(push_nan 2 "--push 0,1,nan" --push 0,1,nan,0.25,0,1,0,0)
frond_trace_bad_input(push_garbled 2 "--push 0,1,a" --push 0,1,a,0.25,0,1,0,0)
frond_trace_bad_input(push_absurd_force 2 "the force" --push 0,1,0,0.25,0,1e9,0,0)
frond_trace_bad_input(sphere_short 2 "--sphere 0,0,0,0,1,1,1,1: expected" --sphere 0,0,0,0,1,1,1,1)
frond_trace_bad_input(sphere_t1_before_t0 2 "T1 (0.5) must be after T0 (1)" --sphere 1,-1,0.25,0,0.5,1,0.25,0,0.1)
frond_trace_bad_input(sphere_radius_zero 2 "R must be a radius" --sphere 0,-1,0.25,0,1,1,0.25,0,0)
frond_trace_bad_input(sphere_nan 2 "--sphere" --sphere 0,-1,0.25,0,1,1,0.25,0,nan)
frond_trace_bad_input(rain_negative 2 "--rain" --rain -1)
frond_trace_bad_input(rain_nan 2 "--rain" --rain nan)
frond_trace_bad_input(rain_absurd 2 "--rain" --rain 1e9)
frond_trace_bad_input(scene_push_t1_before_t0 2 "pushes[0].t1" --scene ${CLI_DIR}/data/push_t1_before_t0.json)
frond_trace_bad_input(scene_sphere_radius_zero 2 "colliders[0].radius" --scene ${CLI_DIR}/data/sphere_radius_zero.json)
frond_trace_bad_input(scene_sphere_keys_backwards 2 "colliders[0].path[1].t"
                      --scene ${CLI_DIR}/data/sphere_keys_backwards.json)
frond_trace_bad_input(scene_rain_negative 2 "rain.rate" --scene ${CLI_DIR}/data/rain_negative.json)
add_test(NAME cli.trace_bad_input.unwritable_csv
         COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} 1 "no-such-dir" --
                 trace --csv @OUT@/no-such-dir/t.csv --svg @OUT@/trace.svg)
add_test(NAME cli.trace_bad_input.missing_csv
         COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} 2 "--csv" -- trace --svg @OUT@/trace.svg)
add_test(NAME cli.trace_bad_input.unwritable_svg_writes_no_csv
         COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} 1 "no-such-dir" --
                 trace --csv @OUT@/trace.csv --svg @OUT@/no-such-dir/t.svg)

# frond export: skinned glTF files the Khronos glTF Validator accepts (tools/setup installs it
# into build/node/), and its bad input, which leaves @OUT@ empty.
add_test(NAME cli.export_files_validate
         COMMAND ${CLI_DIR}/export_ok.sh ${FROND_BIN} ${PROJECT_SOURCE_DIR}/tools/gltf-validate.mjs
                 ${PROJECT_SOURCE_DIR}/tests/data/external ${CLI_DIR}/data/textured_leaf.gltf)
function(frond_export_bad_input name code text)
  add_test(NAME cli.export_bad_input.${name}
           COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} ${code} ${text} -- export ${ARGN})
endfunction()
frond_export_bad_input(unknown_extension 2 "plant.obj" --out @OUT@/plant.obj)
frond_export_bad_input(missing_out 2 "--out" --bake 1)
frond_export_bad_input(missing_model 2 "no-such-model.glb" --model @WORK@/no-such-model.glb --out @OUT@/p.glb)
frond_export_bad_input(model_not_gltf 2 "malformed.json" --model ${CLI_DIR}/data/malformed.json --out @OUT@/p.glb)
frond_export_bad_input(missing_scene 2 "no-such-scene.json" --scene @WORK@/no-such-scene.json --out @OUT@/p.glb)
frond_export_bad_input(bake_negative 2 "--bake" --bake -1 --out @OUT@/p.glb)
frond_export_bad_input(bake_nan 2 "--bake" --bake nan --out @OUT@/p.glb)
frond_export_bad_input(push_short 2 "--push 1,2" --push 1,2 --out @OUT@/p.glb)
frond_export_bad_input(bake_absurd 2 "--bake" --bake 1e9 --out @OUT@/p.glb)
frond_export_bad_input(bake_below_one_frame 2 "one frame" --bake 0.01 --out @OUT@/p.glb)
frond_export_bad_input(too_many_keyframes 2 "keyframes" --bake 3600 --fps 1000 --out @OUT@/p.glb)
frond_export_bad_input(fps_zero 2 "--fps" --bake 1 --fps 0 --out @OUT@/p.glb)
frond_export_bad_input(fps_nan 2 "--fps" --bake 1 --fps nan --out @OUT@/p.glb)
frond_export_bad_input(wind_garbled 2 "--wind 1,x" --bake 1 --wind 1,x --out @OUT@/p.glb)
frond_export_bad_input(unwritable_path 1 "no-such-dir" --out @OUT@/no-such-dir/p.glb)

# The shared flags mean the same in every command: the viewer's wind flags and bench's paths.
foreach(case "bench_unknown_path|--paths gpu,cpux|bench|--paths|gpu,cpux"
             "view_static_skinning|--skinning|view|--skinning|static"
             "view_wind_garbled|--wind 1,x|view|--wind|1,x"
             "view_cut_negative|--cut-at|view|--cut-at|-1"
             "view_samples_three|--samples|view|--samples|3"
             "bench_samples_three|--samples|bench|--samples|3"
             "bench_scene_samples_16|render.samples|bench|--scene|${CLI_DIR}/data/samples_16.json"
             "view_lod_five|--lod|view|--lod|5"
             "view_cull_garbled|--cull|view|--cull|maybe"
             "view_push_short|--push 0,1,2|view|--push|0,1,2"
             "view_sphere_radius_zero|R must be a radius|view|--sphere|0,-1,0.25,0,1,1,0.25,0,0"
             "view_rain_negative|--rain|view|--rain|-5"
             "bench_lod_garbled|--lod|bench|--lod|x"
             "bench_cull_garbled|--cull|bench|--cull|1"
             "bench_scene_lod_medium|render.lod|bench|--scene|${CLI_DIR}/data/lod_medium.json")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 text)
  list(SUBLIST parts 2 -1 command)
  add_test(NAME cli.bad_input.${name}
           COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} 2 ${text} -- ${command})
endforeach()

# glTF models: --model on every command that takes one, and frond info.
set(MODELS_DIR ${PROJECT_SOURCE_DIR}/tests/data/external)
add_test(NAME cli.model_render_and_trace COMMAND ${CLI_DIR}/model_render_ok.sh ${FROND_BIN} ${MODELS_DIR})
add_test(NAME cli.model_info_tables COMMAND ${CLI_DIR}/model_info_ok.sh ${FROND_BIN} ${MODELS_DIR})
add_test(NAME cli.info_field COMMAND ${CLI_DIR}/info_field_ok.sh ${FROND_BIN} ${PROJECT_SOURCE_DIR}/scenes)
add_test(NAME cli.info_species COMMAND ${CLI_DIR}/info_species_ok.sh ${FROND_BIN} ${CLI_DIR}/data ${PROJECT_SOURCE_DIR}/scenes)
add_test(NAME cli.render_camera_path COMMAND ${CLI_DIR}/render_camera_path.sh ${FROND_BIN} ${CLI_DIR}/data)
foreach(kind missing truncated garbage empty)
  foreach(command render view trace bench info)
    add_test(NAME cli.model_bad_input.${kind}_${command}
             COMMAND ${CLI_DIR}/model_bad_input.sh ${FROND_BIN} ${MODELS_DIR} ${kind} ${command})
  endforeach()
endforeach()
add_test(NAME cli.model_bad_input.info_without_model
         COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} 2 "no model" -- info)

# ---- hostile inputs and flags (issue 22)
# Readers: deep nesting, FIFOs, devices, directories, huge values, URIs that leave the model's
# folder, deep node chains. Flags: every empty value, absurd in-range plant counts.
foreach(case deep_scene_trace deep_scene_render deep_scene_export deep_scene_bench deep_scene_view
             deep_extras_info fifo_scene_trace fifo_scene_render fifo_model_info dev_zero_scene
             directory_scene wrong_type_12mb wrong_type_20mb uri_parent_buffer uri_percent_buffer
             uri_absolute_buffer uri_file_buffer uri_parent_image uri_inside node_chain_gltf node_chain_glb)
  add_test(NAME cli.hostile_readers.${case} COMMAND ${CLI_DIR}/hostile_readers.sh ${FROND_BIN} ${case})
endforeach()
foreach(case empty_values plants_100000_render plants_100000_bench plants_100000_view plants_20000_render)
  add_test(NAME cli.hostile_flags.${case} COMMAND ${CLI_DIR}/hostile_flags.sh ${FROND_BIN} ${case})
endforeach()

# ---- hostile outputs (issue 22)
# Every output flag given /dev/full, a symlink to a file, a directory (and a character device
# made with mknod, skipped without root); a disk that fills mid-run; SIGINT and SIGTERM mid-run.
set(hostile_outputs render_out_dev_full render_out_symlink
    render_frame_symlink render_frame_directory render_frame_char_device
    render_sheet_dev_full render_sheet_symlink render_sheet_directory
    trace_csv_dev_full trace_csv_symlink trace_csv_directory
    trace_svg_dev_full trace_svg_symlink trace_svg_directory
    export_out_dev_full export_out_symlink export_out_directory export_out_char_device
    bench_json_dev_full bench_json_symlink bench_json_directory
    render_full_disk render_old_frames_full_disk trace_full_disk export_full_disk
    render_sigint render_sigterm render_old_frames_sigterm trace_sigint trace_sigterm
    export_sigint export_sigterm)
foreach(case ${hostile_outputs})
  add_test(NAME cli.hostile_outputs.${case} COMMAND ${CLI_DIR}/hostile_outputs.sh ${FROND_BIN} ${case})
  set_tests_properties(cli.hostile_outputs.${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 90)
endforeach()

get_property(cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${cli_tests} PROPERTIES LABELS cli ENVIRONMENT FROND_VALIDATION=1)

# Grammar plants (issue 19): a .lsys file goes everywhere a glTF model goes; its bad input is one
# line naming the file and line:column or the step, exit 2, nothing written.
set(GRAMMAR_DIR ${CLI_DIR}/data/grammar)
add_test(NAME cli.grammar_plants_go_everywhere
         COMMAND ${CLI_DIR}/grammar_ok.sh ${FROND_BIN} ${PROJECT_SOURCE_DIR}/tools/gltf-validate.mjs
                 ${GRAMMAR_DIR} ${PROJECT_SOURCE_DIR}/plants)
frond_bad_input(grammar_missing 2 "no-such.lsys" render --model @WORK@/no-such.lsys)
frond_bad_input(grammar_syntax 2 "syntax.lsys:3:14" render --model ${GRAMMAR_DIR}/syntax.lsys)
frond_bad_input(grammar_unclosed_branch 2 "a '[' without its ']'" render --model ${GRAMMAR_DIR}/unclosed.lsys)
frond_bad_input(grammar_no_arrow 2 "missing_arrow.lsys:3:1: rule p1 has no '->'" render --model ${GRAMMAR_DIR}/missing_arrow.lsys)
frond_bad_input(grammar_unknown_surface 2 "unknown_surface.lsys:3:12: unknown surface" render --model ${GRAMMAR_DIR}/unknown_surface.lsys)
frond_bad_input(grammar_probability_sum 2 "add up to 0.9, not 1" render --model ${GRAMMAR_DIR}/probability.lsys)
frond_bad_input(grammar_division_by_zero 2 "divide.lsys: step 2: rule at line 3: division by zero" render --model ${GRAMMAR_DIR}/divide.lsys)
frond_bad_input(grammar_parameter_count 2 "params.lsys:3:15" render --model ${GRAMMAR_DIR}/params.lsys)
frond_bad_input(grammar_grows_past_limit 2 "step 25: the string grows to" render --model ${GRAMMAR_DIR}/grows.lsys)
frond_bad_input(grammar_too_many_segments 2 "more than the limit of 200000" render --model ${GRAMMAR_DIR}/segments.lsys)
function(frond_grammar_bad_input name code text)
  add_test(NAME cli.grammar_bad_input.${name}
           COMMAND ${CLI_DIR}/trace_expect_error.sh ${FROND_BIN} ${code} ${text} -- ${ARGN})
endfunction()
frond_grammar_bad_input(info_syntax 2 "syntax.lsys:3:14" info ${GRAMMAR_DIR}/syntax.lsys)
frond_grammar_bad_input(export_syntax 2 "syntax.lsys:3:14" export --model ${GRAMMAR_DIR}/syntax.lsys --out @OUT@/plant.glb)
frond_grammar_bad_input(trace_division 2 "division by zero" trace --model ${GRAMMAR_DIR}/divide.lsys --csv @OUT@/t.csv)
frond_grammar_bad_input(string_of_gltf 2 "--string" info --string ${CLI_DIR}/data/textured_leaf.gltf)
frond_grammar_bad_input(bench_grow_gltf 2 "--paths grow" bench --paths grow --model ${CLI_DIR}/data/textured_leaf.gltf --json @OUT@/b.json)
frond_grammar_bad_input(bench_grow_mixed 2 "give it alone" bench --paths grow,gpu --model ${GRAMMAR_DIR}/bush.lsys --json @OUT@/b.json)
