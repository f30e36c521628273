find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per concept folder: tests/<folder>/*.cpp -> liex_test_<folder>.
set(LIEX_TEST_FOLDERS lie linalg kinematics image io render eval learn tracking estimation action baseline pipeline)
foreach(folder IN LISTS LIEX_TEST_FOLDERS)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  set(target liex_test_${folder})
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE liex::liex liex_dev_flags GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT "LIEX_DATA_DIR=${LIEX_DATA_DIR}")
endforeach()

# The CNN baseline (examples/baselines, LibTorch): only with LIEX_WITH_CNN.
if(LIEX_WITH_CNN)
  add_executable(liex_test_cnn cnn/test_cnn_baseline.cpp)
  target_include_directories(liex_test_cnn PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(liex_test_cnn PRIVATE liex_cnn_baseline liex::liex liex_dev_flags GTest::gtest GTest::gtest_main)
  gtest_discover_tests(liex_test_cnn DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120)
endif()

# Consumer projects: one through find_package against an install prefix, one through add_subdirectory.
set(consumer_dir ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DLIEX_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DLIEX_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${consumer_dir}/find_package -DMODE=find_package
    -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
add_test(NAME consumer.add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DLIEX_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DLIEX_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${consumer_dir}/add_subdirectory -DMODE=add_subdirectory
    -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer.find_package consumer.add_subdirectory PROPERTIES TIMEOUT 600 RUN_SERIAL ON)

# Command-line checks of the example programs (real-data ones only when the data is present).
if(LIEX_BUILD_EXAMPLES)
  if(EXISTS ${LIEX_DATA_DIR}/nyu/nyu_test_groundtruth_label_first200.txt)
    add_test(NAME cli.eval.nyu_lie_x
      COMMAND liex-eval --gt ${LIEX_DATA_DIR}/nyu/nyu_test_groundtruth_label_first200.txt
              --pred ${LIEX_DATA_DIR}/nyu/IJCV16_NYU_LieX_first200.txt --format uvd
              --json ${CMAKE_CURRENT_BINARY_DIR}/cli/eval.json --plot ${CMAKE_CURRENT_BINARY_DIR}/cli/eval.svg)
    set_tests_properties(cli.eval.nyu_lie_x PROPERTIES
      PASS_REGULAR_EXPRESSION "mean joint error \\(mm\\)  11\\.3872.*\n +40 +0\\.805")
  endif()
  add_test(NAME cli.eval.rejects_missing_file COMMAND liex-eval --gt /nonexistent/gt.txt --pred /nonexistent/p.txt)
  set_tests_properties(cli.eval.rejects_missing_file PROPERTIES WILL_FAIL ON)
endif()

# liex-actions: a synthetic manifest written here (metres, --unit m; runs without data), argument
# errors, and the converters + subject-split experiments on the real UTKinect and Florence3D data.
if(LIEX_BUILD_EXAMPLES)
  set(actions_dir ${CMAKE_CURRENT_BINARY_DIR}/cli/actions)
  # Two classes of a straight 5-joint mouse spine (joints 10 mm apart) moving 100 mm per frame
  # sideways ("side") or along itself ("ahead"); subjects 1-4, one sequence per class and subject,
  # 8 frames, coordinates in metres.
  set(synthetic_manifest "sequence,label,subject\n")
  foreach(subject 1 2 3 4)
    foreach(label side ahead)
      set(text "")
      foreach(k 0 1 2 3 4 5 6 7)
        set(line "")
        foreach(j 0 1 2 3 4)
          if(label STREQUAL "side")
            string(APPEND line "0.${k}${subject} 0.0${j} -0.85 ")
          else()
            string(APPEND line "0.00${subject} 0.${k}${j} -0.85 ")
          endif()
        endforeach()
        string(APPEND text "${line}\n")
      endforeach()
      file(WRITE ${actions_dir}/synthetic/seq/${label}_${subject}.txt "${text}")
      string(APPEND synthetic_manifest "seq/${label}_${subject}.txt,${label},${subject}\n")
    endforeach()
  endforeach()
  file(WRITE ${actions_dir}/synthetic/manifest.csv "${synthetic_manifest}")
  add_test(NAME cli.actions.synthetic_metres
    COMMAND liex-actions --manifest ${actions_dir}/synthetic/manifest.csv --skeleton ${LIEX_SKELETON_DIR_BUILD}/mouse.json
            --unit m --train-subjects 1,2 --features lie --trees 20 --min-samples 2 --quiet
            --json ${actions_dir}/synthetic/result.json --out ${actions_dir}/synthetic/out)
  set_tests_properties(cli.actions.synthetic_metres PROPERTIES FIXTURES_SETUP actions_synthetic
    PASS_REGULAR_EXPRESSION "sequences +8 used, 0 skipped \\(train 4, test 4\\).*== lie features \\(840 dims\\): accuracy 100\\.00%")
  add_test(NAME cli.actions.synthetic_json COMMAND ${CMAKE_COMMAND} -E cat ${actions_dir}/synthetic/result.json)
  set_tests_properties(cli.actions.synthetic_json PROPERTIES FIXTURES_REQUIRED actions_synthetic
    PASS_REGULAR_EXPRESSION "\"accuracy\": 1\\.0,\n  \"n_train\": 4,\n  \"n_test\": 4,\n  \"features\": \"lie\",\n  \"per_class\": {\n    \"side\": {\n      \"precision\": 1\\.0")
  add_test(NAME cli.actions.rejects_missing_manifest
    COMMAND liex-actions --manifest /nonexistent/manifest.csv --skeleton mouse --train-subjects 1)
  set_tests_properties(cli.actions.rejects_missing_manifest PROPERTIES WILL_FAIL ON)
  add_test(NAME cli.actions.rejects_unknown_skeleton
    COMMAND liex-actions --manifest ${actions_dir}/synthetic/manifest.csv --skeleton no_such_skeleton --train-subjects 1)
  set_tests_properties(cli.actions.rejects_unknown_skeleton PROPERTIES WILL_FAIL ON)
  # --fish-synthetic on a reduced set (2 sequences per class and fish, ≤ 48 frames, small forests),
  # with a 400-frame continuous recording; the CSVs it writes.
  add_test(NAME cli.actions.fish_synthetic
    COMMAND liex-actions --fish-synthetic --fish-train 90 --fish-test 36 --fish-max-frames 48 --features both
            --trees 10 --depth 10 --min-samples 2 --continuous 400 --quiet
            --json ${actions_dir}/fish/result.json --out ${actions_dir}/fish/out)
  set_tests_properties(cli.actions.fish_synthetic PROPERTIES FIXTURES_SETUP actions_fish
    PASS_REGULAR_EXPRESSION "sequences +126 \\(train 90: fish 1-5, test 36: fish 6-7\\), 7-48 frames.*== lie features \\(252 dims\\): accuracy ([6-9][0-9]|100)\\..*== joints features \\(888 dims\\).*continuous labelling")
  add_test(NAME cli.actions.fish_bouts_csv COMMAND ${CMAKE_COMMAND} -E cat ${actions_dir}/fish/out/bouts.csv)
  set_tests_properties(cli.actions.fish_bouts_csv PROPERTIES FIXTURES_REQUIRED actions_fish
    PASS_REGULAR_EXPRESSION "^start_frame,end_frame,label,mean_probability\n[0-9]+,[0-9]+,[A-Za-z-]+,0\\.[0-9]+\n")
  add_test(NAME cli.actions.fish_frame_labels_csv COMMAND ${CMAKE_COMMAND} -E cat ${actions_dir}/fish/out/frame_labels.csv)
  set_tests_properties(cli.actions.fish_frame_labels_csv PROPERTIES FIXTURES_REQUIRED actions_fish
    PASS_REGULAR_EXPRESSION "^frame,label,probability,truth\n0,[A-Za-z-]+,[01]\\.[0-9]+,[A-Za-z-]+\n")
  # --repeats with --fish-synthetic: the data and R_a of seeds 1-3; each kind's spread and the gap's.
  add_test(NAME cli.actions.fish_repeats
    COMMAND liex-actions --fish-synthetic --fish-train 90 --fish-test 36 --fish-max-frames 48 --features both
            --trees 10 --depth 10 --min-samples 2 --repeats 3 --quiet --json ${actions_dir}/fish/repeats.json)
  set_tests_properties(cli.actions.fish_repeats PROPERTIES FIXTURES_SETUP actions_fish_repeats
    PASS_REGULAR_EXPRESSION "== over 3 seeds \\(1-3; data and R_a\\): per seed lie joints \\(%\\)\n  1 [0-9.]+ [0-9.]+\n  2 [0-9.]+ [0-9.]+\n  3 [0-9.]+ [0-9.]+\nlie +accuracy mean [0-9.]+%.*\njoints +accuracy mean.*\nLie - joints gap mean [-+][0-9.]+ points.*: [0-3] / 3")
  # ... and its second seed is the run --seed 2 gives on its own.
  add_test(NAME cli.actions.fish_seed2
    COMMAND liex-actions --fish-synthetic --fish-train 90 --fish-test 36 --fish-max-frames 48 --features both
            --trees 10 --depth 10 --min-samples 2 --seed 2 --quiet --json ${actions_dir}/fish/seed2.json)
  set_tests_properties(cli.actions.fish_seed2 PROPERTIES FIXTURES_SETUP actions_fish_repeats)
  add_test(NAME cli.actions.fish_repeat_matches_seed2
    COMMAND ${CMAKE_COMMAND} -DREPEATS=${actions_dir}/fish/repeats.json -DRUN=${actions_dir}/fish/seed2.json -DINDEX=1
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/repeat_matches_run.cmake)
  set_tests_properties(cli.actions.fish_repeat_matches_seed2 PROPERTIES FIXTURES_REQUIRED actions_fish_repeats)
  # The full-pipeline mode: a model file that does not exist is refused; a tiny run (9 + 9 sequences of
  # ≤ 12 frames, rendered and estimated with a fish quick-preset model trained in-process).
  add_test(NAME cli.actions.fish_pipeline_rejects_missing_model
    COMMAND liex-actions --fish-synthetic --fish-noise pipeline --fish-model /nonexistent/model.liexmodel
            --fish-train 9 --fish-test 9 --quiet)
  set_tests_properties(cli.actions.fish_pipeline_rejects_missing_model PROPERTIES WILL_FAIL ON)
  add_test(NAME cli.actions.fish_pipeline
    COMMAND liex-actions --fish-synthetic --fish-noise pipeline --fish-train 9 --fish-test 9 --fish-max-frames 12
            --features lie --trees 10 --quiet)
  set_tests_properties(cli.actions.fish_pipeline PROPERTIES
    PASS_REGULAR_EXPRESSION "pipeline +estimate, K_t 10: [0-9]+ frames of 18 sequences.*pose error +[0-9.]+ mm.*== lie features")

  if(EXISTS ${LIEX_DATA_DIR}/florence3d/Florence_dataset_WorldCoordinates.txt)
    add_test(NAME cli.actions.convert_florence3d
      COMMAND liex-actions --convert florence3d --data ${LIEX_DATA_DIR}/florence3d --out ${actions_dir}/florence3d --quiet)
    set_tests_properties(cli.actions.convert_florence3d PROPERTIES FIXTURES_SETUP actions_florence3d
      PASS_REGULAR_EXPRESSION "sequences +215\nframes +4016\nsubjects +10\nclasses +9")
    add_test(NAME cli.actions.florence3d
      COMMAND liex-actions --manifest ${actions_dir}/florence3d/manifest.csv --skeleton florence3d15 --unit mm
              --train-subjects 1,3,5,7,9 --features both --fit-iterations 10 --trees 30 --quiet
              --json ${actions_dir}/florence3d/result.json --out ${actions_dir}/florence3d/out)
    set_tests_properties(cli.actions.florence3d PROPERTIES FIXTURES_REQUIRED actions_florence3d
      PASS_REGULAR_EXPRESSION "train 109, test 106.*== lie features \\(2520 dims\\): accuracy ([7-9][0-9]|100)\\.")
  endif()
  if(EXISTS ${LIEX_DATA_DIR}/utkinect/actionLabel.txt)
    add_test(NAME cli.actions.convert_utkinect
      COMMAND liex-actions --convert utkinect --data ${LIEX_DATA_DIR}/utkinect --out ${actions_dir}/utkinect --quiet)
    set_tests_properties(cli.actions.convert_utkinect PROPERTIES FIXTURES_SETUP actions_utkinect
      PASS_REGULAR_EXPRESSION "sequences +199\nframes +6053\nsubjects +10\nclasses +10\nwarnings +1")
    add_test(NAME cli.actions.utkinect
      COMMAND liex-actions --manifest ${actions_dir}/utkinect/manifest.csv --skeleton kinect_sdk20 --unit mm
              --train-subjects 1,3,5,7,9 --features lie --min-frames 5 --fit-iterations 5 --per-frame-scale --trees 30
              --quiet --json ${actions_dir}/utkinect/result.json)
    set_tests_properties(cli.actions.utkinect PROPERTIES FIXTURES_REQUIRED actions_utkinect
      PASS_REGULAR_EXPRESSION "train 100, test 99.*== lie features \\(3360 dims\\): accuracy (8[0-9]|9[0-9]|100)\\.")
  endif()
endif()

# liex-estimate: a test-only program writes a tiny trained mouse estimator, a corrupted copy and four
# PNGs (three rendered mice, one empty frame); then model errors and an end-to-end run whose CSV
# must list every frame (the empty one as no_object) and whose poses must not depend on --threads.
if(LIEX_BUILD_EXAMPLES)
  add_executable(liex_make_estimate_fixture estimation/fixture/make_estimate_fixture.cpp)
  target_include_directories(liex_make_estimate_fixture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(liex_make_estimate_fixture PRIVATE liex::liex liex_dev_flags)
  set(estimate_dir ${CMAKE_CURRENT_BINARY_DIR}/cli/estimate)
  add_test(NAME cli.estimate.fixture COMMAND liex_make_estimate_fixture ${estimate_dir})
  set_tests_properties(cli.estimate.fixture PROPERTIES FIXTURES_SETUP estimate_fixture)
  add_test(NAME cli.estimate.rejects_missing_model
    COMMAND liex-estimate --model ${estimate_dir}/no_such_model.liex --input ${estimate_dir}/input
            --camera lie-x-mouse-primesense --output ${estimate_dir}/missing.txt)
  set_tests_properties(cli.estimate.rejects_missing_model PROPERTIES FIXTURES_REQUIRED estimate_fixture
    PASS_REGULAR_EXPRESSION "liex-estimate: error: model file '[^']*no_such_model\\.liex'")
  add_test(NAME cli.estimate.rejects_corrupt_model
    COMMAND liex-estimate --model ${estimate_dir}/corrupt.liex --input ${estimate_dir}/input
            --camera lie-x-mouse-primesense --output ${estimate_dir}/corrupt.txt)
  set_tests_properties(cli.estimate.rejects_corrupt_model PROPERTIES FIXTURES_REQUIRED estimate_fixture
    PASS_REGULAR_EXPRESSION "liex-estimate: error: model file '[^']*corrupt\\.liex': corrupted: payload checksum mismatch")
  add_test(NAME cli.estimate.rejects_unknown_camera
    COMMAND liex-estimate --model ${estimate_dir}/model.liex --input ${estimate_dir}/input
            --camera no-such-camera --output ${estimate_dir}/camera.txt)
  set_tests_properties(cli.estimate.rejects_unknown_camera PROPERTIES FIXTURES_REQUIRED estimate_fixture
    PASS_REGULAR_EXPRESSION "liex-estimate: error: --camera: unknown preset 'no-such-camera'")
  add_test(NAME cli.estimate.mouse
    COMMAND liex-estimate --model ${estimate_dir}/model.liex --input ${estimate_dir}/input
            --camera lie-x-mouse-primesense --output ${estimate_dir}/poses.txt --csv ${estimate_dir}/frames.csv
            --threads 2 --seed 5)
  add_test(NAME cli.estimate.mouse_one_thread
    COMMAND liex-estimate --model ${estimate_dir}/model.liex --input ${estimate_dir}/input
            --camera lie-x-mouse-primesense --output ${estimate_dir}/poses_1thread.txt --threads 1 --seed 5 --quiet)
  add_test(NAME cli.estimate.mouse_intrinsics
    COMMAND liex-estimate --model ${estimate_dir}/model.liex --input ${estimate_dir}/input --format depth16
            --camera 570.3,570.3,319.5,239.5 --output ${estimate_dir}/poses_intrinsics.txt --quiet)
  add_test(NAME cli.estimate.mouse_consensus
    COMMAND liex-estimate --model ${estimate_dir}/model.liex --input ${estimate_dir}/input
            --camera lie-x-mouse-primesense --output ${estimate_dir}/poses_consensus.txt --select consensus
            --consensus 0.5 --quiet)
  add_test(NAME cli.estimate.rejects_bad_consensus
    COMMAND liex-estimate --model ${estimate_dir}/model.liex --input ${estimate_dir}/input
            --camera lie-x-mouse-primesense --output ${estimate_dir}/bad.txt --select consensus --consensus 0)
  set_tests_properties(cli.estimate.rejects_bad_consensus PROPERTIES FIXTURES_REQUIRED estimate_fixture
    PASS_REGULAR_EXPRESSION "--consensus: '0' is not in \\(0, 1\\]")
  set_tests_properties(cli.estimate.mouse cli.estimate.mouse_one_thread cli.estimate.mouse_intrinsics
    cli.estimate.mouse_consensus PROPERTIES
    FIXTURES_REQUIRED estimate_fixture FIXTURES_SETUP estimate_run
    PASS_REGULAR_EXPRESSION "frames 4: 3 estimated, 1 no_object")
  add_test(NAME cli.estimate.csv COMMAND ${CMAKE_COMMAND} -E cat ${estimate_dir}/frames.csv)
  set_tests_properties(cli.estimate.csv PROPERTIES FIXTURES_REQUIRED estimate_run
    PASS_REGULAR_EXPRESSION "^frame,file,predicted_error_mm,status\n0,frame_000\\.png,[0-9]+\\.[0-9]+,ok\n1,frame_001\\.png,[0-9]+\\.[0-9]+,ok\n2,frame_002\\.png,[0-9]+\\.[0-9]+,ok\n3,frame_003\\.png,nan,no_object\n$")
  add_test(NAME cli.estimate.poses COMMAND ${CMAKE_COMMAND} -E cat ${estimate_dir}/poses.txt)
  set_tests_properties(cli.estimate.poses PROPERTIES FIXTURES_REQUIRED estimate_run
    PASS_REGULAR_EXPRESSION "# liex pose sequence: 4 frames, 5 joints.*\n[-0-9][^n]*\n[-0-9][^n]*\n[-0-9][^n]*\nnan nan nan nan nan nan nan nan nan nan nan nan nan nan nan\n$")
  add_test(NAME cli.estimate.threads_independent
    COMMAND ${CMAKE_COMMAND} -E compare_files ${estimate_dir}/poses.txt ${estimate_dir}/poses_1thread.txt)
  set_tests_properties(cli.estimate.threads_independent PROPERTIES FIXTURES_REQUIRED estimate_run)
endif()

# The Lie-X tracker's no-allocation check replaces the global allocation functions, so it is a test
# program of its own (tests/tracking_alloc/), outside the per-folder loop above.
add_executable(liex_test_tracking_alloc ${CMAKE_CURRENT_SOURCE_DIR}/tracking_alloc/test_lie_x_tracker_alloc.cpp)
target_include_directories(liex_test_tracking_alloc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(liex_test_tracking_alloc PRIVATE liex::liex liex_dev_flags GTest::gtest GTest::gtest_main)
gtest_discover_tests(liex_test_tracking_alloc DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120)

# Species pipelines: the mouse quick preset end to end (real S1/S2 → S3 when the data is present,
# the pose sampler otherwise), its JSON, and argument errors. Release pass only (see scripts/test.sh).
if(LIEX_BUILD_EXAMPLES)
  set(species_dir ${CMAKE_CURRENT_BINARY_DIR}/cli/species)
  add_test(NAME cli.species.mouse_quick
    COMMAND liex-mouse --preset quick --quiet --threads 2 --out ${species_dir}/mouse --json ${species_dir}/mouse.json)
  set_tests_properties(cli.species.mouse_quick PROPERTIES FIXTURES_SETUP species_mouse ENVIRONMENT LIEX_DATA_DIR=${LIEX_DATA_DIR}
    PASS_REGULAR_EXPRESSION "RF baseline +[0-9.]+.*Lie-X w/o multiple initial poses +[0-9.]+.*Lie-X w/o learned metric +[0-9.]+.*Lie-X +[0-9.]+.*Spearman")
  add_test(NAME cli.species.mouse_quick_json COMMAND ${CMAKE_COMMAND} -E cat ${species_dir}/mouse.json)
  set_tests_properties(cli.species.mouse_quick_json PROPERTIES FIXTURES_REQUIRED species_mouse
    PASS_REGULAR_EXPRESSION "\"species\": \"mouse\",\n  \"preset\": \"quick\",\n  \"n_train\": [0-9]+,\n  \"n_test\": [0-9]+,\n  \"methods\": {\n    \"rf\": {\n      \"mean_joint_error_mm\": [0-9.]+,\n      \"fps\": [0-9.]+")
  add_test(NAME cli.species.mouse_quick_frame_errors COMMAND ${CMAKE_COMMAND} -E cat ${species_dir}/mouse/frame_errors.csv)
  set_tests_properties(cli.species.mouse_quick_frame_errors PROPERTIES FIXTURES_REQUIRED species_mouse
    PASS_REGULAR_EXPRESSION "^frame,origin,[a-z_,]*liex_mm,liex_consensus_mm,liex_predicted_mm,liex_best_candidate_mm\n0,[^\n]+,[0-9.e+-]+\n1,")
  # --model: the saved quick model evaluated again without training (no training frames rendered).
  add_test(NAME cli.species.mouse_saved_model
    COMMAND liex-mouse --preset quick --quiet --threads 2 --model ${species_dir}/mouse/model.liexmodel --set rf=0 --set cnn=0
            --set consensus.radius=0.5 --json ${species_dir}/mouse_saved_model.json)
  set_tests_properties(cli.species.mouse_saved_model PROPERTIES FIXTURES_REQUIRED species_mouse ENVIRONMENT LIEX_DATA_DIR=${LIEX_DATA_DIR}
    PASS_REGULAR_EXPRESSION "model [^\n]*model.liexmodel, [0-9]+ test frames.*Lie-X +[0-9.]+.*metric consensus \\(beyond\\) +[0-9.]+"
    FAIL_REGULAR_EXPRESSION "RF baseline|training:")
  # --set retrain.metric=1: a new metric for the saved cascade, trained on the same training set.
  add_test(NAME cli.species.mouse_retrained_metric
    COMMAND liex-mouse --preset quick --quiet --threads 2 --model ${species_dir}/mouse/model.liexmodel --set rf=0 --set cnn=0
            --set retrain.metric=1 --set perturb.shift=6 --out ${species_dir}/mouse_retrained)
  set_tests_properties(cli.species.mouse_retrained_metric PROPERTIES FIXTURES_REQUIRED species_mouse ENVIRONMENT LIEX_DATA_DIR=${LIEX_DATA_DIR}
    PASS_REGULAR_EXPRESSION "training: metric [0-9.]+ s \\([0-9]+ samples\\) for the cascade of [^\n]*model.liexmodel.*Lie-X +[0-9.]+.*wrote [^\n]*mouse_retrained \\(model.liexmodel")
  # liex-track with the saved quick model on the first frames of the real mouse test track (the
  # README demo's tracking step).
  if(EXISTS ${LIEX_DATA_DIR}/bii/mouse/S3.txt)
    add_test(NAME cli.track.mouse_saved_model
      COMMAND liex-track --model ${species_dir}/mouse/model.liexmodel --frames 30 --quiet --threads 2
              --json ${species_dir}/track.json)
    set_tests_properties(cli.track.mouse_saved_model PROPERTIES FIXTURES_REQUIRED species_mouse ENVIRONMENT LIEX_DATA_DIR=${LIEX_DATA_DIR}
      PASS_REGULAR_EXPRESSION "mouse: 30 frames of S3.txt.*per-frame estimation \\(K_t = [0-9]+\\) +[0-9.]+ mm.*Lie-X tracking \\(K_r = 200\\) +[0-9.]+ mm")
    add_test(NAME cli.track.rejects_missing_model COMMAND liex-track --model /nonexistent/model.liexmodel --frames 5 --quiet)
    set_tests_properties(cli.track.rejects_missing_model PROPERTIES ENVIRONMENT LIEX_DATA_DIR=${LIEX_DATA_DIR}
      PASS_REGULAR_EXPRESSION "liex-track: error: model file '/nonexistent/model.liexmodel': file not found")
  endif()
  add_test(NAME cli.species.rejects_retrain_without_model COMMAND liex-mouse --preset quick --quiet --set retrain.metric=1)
  set_tests_properties(cli.species.rejects_retrain_without_model PROPERTIES WILL_FAIL ON)
  add_test(NAME cli.species.rejects_missing_model COMMAND liex-mouse --preset quick --quiet --model /nonexistent/model.liexmodel)
  set_tests_properties(cli.species.rejects_missing_model PROPERTIES WILL_FAIL ON)
  add_test(NAME cli.species.rejects_unknown_preset COMMAND liex-mouse --preset fastest)
  set_tests_properties(cli.species.rejects_unknown_preset PROPERTIES WILL_FAIL ON)
  add_test(NAME cli.species.rejects_missing_test_file COMMAND liex-fish --preset quick --quiet --test /nonexistent/S9.txt)
  set_tests_properties(cli.species.rejects_missing_test_file PROPERTIES WILL_FAIL ON)
  add_test(NAME cli.species.rejects_bad_override COMMAND liex-hand --preset quick --set metric.trees=many)
  set_tests_properties(cli.species.rejects_bad_override PROPERTIES WILL_FAIL ON)
  # --set liex=0: the baselines only (no Lie-X rows, no model file).
  add_test(NAME cli.species.baselines_only
    COMMAND liex-fish --preset quick --quiet --threads 2 --set liex=0 --set cnn=0 --set train.stride=9 --set test.stride=9
            --json ${species_dir}/fish_baselines.json)
  set_tests_properties(cli.species.baselines_only PROPERTIES ENVIRONMENT LIEX_DATA_DIR=${LIEX_DATA_DIR}
    PASS_REGULAR_EXPRESSION "RF baseline +[0-9.]+" FAIL_REGULAR_EXPRESSION "Lie-X|Spearman")
  add_test(NAME cli.species.rejects_no_method COMMAND liex-fish --preset quick --quiet --set liex=0 --set rf=0 --set cnn=0)
  set_tests_properties(cli.species.rejects_no_method PROPERTIES WILL_FAIL ON)
endif()
