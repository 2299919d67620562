# learn/ (Python, Debian's PyTorch): its unit tests and the training smoke test (docs/learn.md).
# Both need /usr/bin/python3 with torch, torchvision, cv2 and onnx (scripts/test.sh installs them).
add_test(NAME learn_python_units
         COMMAND /usr/bin/python3 -m unittest discover -s learn/tests -t .
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME learn_training_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/training_smoke.sh $<TARGET_FILE:lintel>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(learn_python_units learn_training_smoke PROPERTIES
                     TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;OMP_NUM_THREADS=1")
set_tests_properties(learn_training_smoke PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME learn_handle_training_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/handle_training_smoke.sh $<TARGET_FILE:lintel>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(learn_handle_training_smoke PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;OMP_NUM_THREADS=1")
