# One GoogleTest executable per module, mirroring src/. Reference clips come from
# MOCAP_REFERENCE_DIR (default ../shared/mocap beside the checkout) or, at run time, from the
# MOCAP_REFERENCE_DATA environment variable; tests that need them skip when absent.
include(GoogleTest)

set(MOCAP_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/../shared/mocap" CACHE PATH
    "Folder of the CMU reference clips used by tests and benchmarks")

# GL_TESTS: a gtest filter of the executable's tests that make a GL context (in the binary they
# run): they get the label gl too, as scripts/test-sanitize runs those without LeakSanitizer.
function(mocap_test name)
    cmake_parse_arguments(ARG "" "LABEL;GL_TESTS" "SOURCES;DEPS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} Eigen3::Eigen GTest::gtest_main mocap_warnings)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE
        MOCAP_REFERENCE_DIR="${MOCAP_REFERENCE_DIR}"
        MOCAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
        MOCAP_BINARY="$<TARGET_FILE:mocap-render>"
        MOCAP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
    if(ARG_GL_TESTS)
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${ARG_GL_TESTS}")
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${ARG_GL_TESTS}"
                             PROPERTIES LABELS gl)
    elseif(ARG_LABEL)
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${ARG_LABEL})
    else()
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
    endif()
endfunction()

mocap_test(core_test SOURCES core/error_test.cpp core/file_io_test.cpp core/image_test.cpp DEPS mocap_core)
mocap_test(math_test SOURCES math/rotation_test.cpp DEPS mocap_math)
mocap_test(acclaim_test
    SOURCES acclaim/tokenizer_test.cpp acclaim/asf_parser_test.cpp acclaim/amc_parser_test.cpp
            acclaim/reference_clips_test.cpp
    DEPS mocap_acclaim)
mocap_test(anim_test
    SOURCES anim/skeleton_test.cpp anim/forward_kinematics_test.cpp anim/sampling_test.cpp
            anim/time_map_test.cpp anim/warp_reference_test.cpp anim/euler_export_test.cpp
            anim/reference_fk_test.cpp
    DEPS mocap_acclaim mocap_anim)
mocap_test(bvh_test SOURCES bvh/bvh_parser_test.cpp bvh/bvh_writer_test.cpp
           DEPS mocap_bvh mocap_acclaim mocap_anim)
mocap_test(blender_test SOURCES blender/blender_import_test.cpp
           DEPS mocap_bvh mocap_acclaim mocap_anim nlohmann_json::nlohmann_json LABEL blender)
target_compile_definitions(blender_test PRIVATE
    MOCAP_BLENDER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/blender/joint_heads.py")
mocap_test(scene_test SOURCES scene/framing_test.cpp scene/figure_test.cpp DEPS mocap_app)
mocap_test(sim_test SOURCES sim/ball_test.cpp DEPS mocap_sim mocap_acclaim mocap_anim)
add_library(mocap_test_decode STATIC video/decode_video.cpp video/write_video.cpp)
target_link_libraries(mocap_test_decode PUBLIC mocap_core PkgConfig::FFmpeg PRIVATE mocap_warnings)
target_include_directories(mocap_test_decode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/video)
mocap_test(video_test SOURCES video/video_sink_test.cpp DEPS mocap_video mocap_test_decode)
mocap_test(frame_converter_test SOURCES video/frame_converter_test.cpp DEPS mocap_video)
mocap_test(frame_pipeline_test SOURCES pipeline/frame_pipeline_test.cpp DEPS mocap_pipeline)
mocap_test(spec_test SOURCES spec/frame_range_test.cpp spec/manifest_reader_test.cpp
                             spec/settings_table_test.cpp DEPS mocap_spec)
mocap_test(app_test SOURCES app/cli_test.cpp app/bvh_cli_test.cpp app/joints_json_test.cpp
                            app/signals_test.cpp
           DEPS mocap_app nlohmann_json::nlohmann_json
           GL_TESTS "BvhCli.RenderTakesABvhAlone:BvhCli.ConvertWritesBvhToStandardOutputAndTheDefaultBallNeedsNoHand")
add_dependencies(app_test mocap-render)
mocap_test(compare_test SOURCES app/compare_test.cpp
           DEPS mocap_io mocap_test_decode nlohmann_json::nlohmann_json pugixml::pugixml)
add_dependencies(compare_test mocap-render)
# docs/settings.md is generated from the option table: it must be what the binary prints
# (after changing a setting, run `build/mocap-render settings > docs/settings.md`).
add_test(NAME Docs.SettingsReferenceIsCurrent
         COMMAND sh -c "\"$1\" settings | diff -u \"$2\" -" sh $<TARGET_FILE:mocap-render>
                 ${PROJECT_SOURCE_DIR}/docs/settings.md)

# The demo data's generator (Python, stdlib only) is an independent FK implementation: the data
# must equal its output, and the C++ joints must equal its joints.
# GL tests: need only OSMesa, which every build has; labelled `gl`.
if(MOCAP_BUILD_GL_TESTS)
    mocap_test(gl_test SOURCES gl/context_test.cpp DEPS mocap_render mocap_gl LABEL gl)
    mocap_test(renderer_test SOURCES render/renderer_test.cpp DEPS mocap_render mocap_gl LABEL gl)
    mocap_test(render_test SOURCES render/golden_test.cpp render/golden_command_test.cpp
               DEPS mocap_compare mocap_io PkgConfig::OpenImageIO nlohmann_json::nlohmann_json fmt::fmt
                    pugixml::pugixml
               LABEL gl)
    target_compile_definitions(render_test PRIVATE
        MOCAP_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden_images"
        MOCAP_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test_output")
    add_dependencies(render_test mocap-render)
    mocap_test(video_render_test SOURCES render/video_render_test.cpp
               DEPS mocap_io mocap_pipeline mocap_test_decode nlohmann_json::nlohmann_json
               LABEL gl)
    add_dependencies(video_render_test mocap-render)
    mocap_test(batch_test SOURCES app/batch_test.cpp
               DEPS mocap_core mocap_test_decode nlohmann_json::nlohmann_json LABEL gl)
    add_dependencies(batch_test mocap-render)
    # A batch's gallery in a real browser (headless Chromium); the screenshot is left to look at.
    add_test(NAME Gallery.RendersInChromium
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/gallery_test.sh
                     $<TARGET_FILE:mocap-render> ${PROJECT_SOURCE_DIR}/data
                     ${CMAKE_CURRENT_BINARY_DIR}/tmp/gallery ${PROJECT_BINARY_DIR}/test_output/gallery.png)
    set_tests_properties(Gallery.RendersInChromium PROPERTIES LABELS "gl;browser" SKIP_RETURN_CODE 77
                         TIMEOUT 120)
    # A failing comparison's HTML report in the same browser; its screenshot is left to look at.
    add_test(NAME CompareReport.RendersInChromium
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/compare_report_test.sh
                     $<TARGET_FILE:mocap-render> ${PROJECT_SOURCE_DIR}/data
                     ${CMAKE_CURRENT_BINARY_DIR}/tmp/compare_report
                     ${PROJECT_BINARY_DIR}/test_output/compare_report.png)
    set_tests_properties(CompareReport.RendersInChromium PROPERTIES LABELS "gl;browser"
                         SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
    target_compile_definitions(app_test PRIVATE MOCAP_PYTHON="${Python3_EXECUTABLE}")
    add_test(NAME DataGenerator.ReproducesTheCommittedData
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/data/check_generated.sh ${Python3_EXECUTABLE}
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tmp/generated)
else()
    message(STATUS "python3 not found: the data generator checks are skipped (apt-get install python3)")
endif()

# --- Bad inputs (issue #7) -------------------------------------------------------------------
# Malformed and hostile inputs through the real binary, listed in tests/bad_inputs/cases.txt:
# exit codes, one-line located errors, no damaged, partial or temporary outputs, no crash, hang
# or unbounded memory (RLIMIT_AS; off under AddressSanitizer, which reserves terabytes of address
# space, and with a longer timeout there). Plus the parsers' limit tests.
mocap_test(bad_input_unit_test SOURCES acclaim/amc_limits_test.cpp spec/scene_reader_test.cpp
           DEPS mocap_spec mocap_acclaim)
if(Python3_Interpreter_FOUND)
    if(MOCAP_SANITIZE)
        set(mocap_bad_input_limits --memory-mb 0 --timeout 120)
    else()
        set(mocap_bad_input_limits --memory-mb 4096 --timeout 20)
    endif()
    add_test(NAME BadInputs.Corpus
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run_bad_inputs.py
                     --binary $<TARGET_FILE:mocap-render> --data ${PROJECT_SOURCE_DIR}/data
                     --work ${CMAKE_CURRENT_BINARY_DIR}/tmp/bad_inputs ${mocap_bad_input_limits})
    set_tests_properties(BadInputs.Corpus PROPERTIES TIMEOUT 3600)
    # The corpus runs the binary: building the tests builds it.
    add_custom_target(bad_inputs_corpus ALL)
    add_dependencies(bad_inputs_corpus mocap-render)
endif()

# --- Slurm ------------------------------------------------------------------------------------
# scripts/slurm/submit on a real single-node cluster (tests/slurm/cluster.sh, in a temp dir): its
# outputs equal a local batch's, whole, chunked and after a running task was cancelled and
# requeued. Needs root and the Slurm packages; skips without them (fails with
# MOCAP_REQUIRE_SLURM=1, as in CI). Its array tasks use both of a 2-core machine's CPUs. Label gl:
# its renders make GL contexts (scripts/test-sanitize runs those without leak checks).
add_test(NAME Slurm.SubmitEqualsLocalBatchAndSurvivesRequeue
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:mocap-render>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.SubmitEqualsLocalBatchAndSurvivesRequeue PROPERTIES LABELS "gl;slurm"
                     SKIP_RETURN_CODE 77 TIMEOUT 300 PROCESSORS 2)
