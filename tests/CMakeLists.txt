find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per concept folder: tests/<folder>/*.cpp -> liex_test_<folder>.
set(LIEX_TEST_FOLDERS lie kinematics image io render eval learn tracking estimation action)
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
