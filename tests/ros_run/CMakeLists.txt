# lintel run on ROS 1 bags (docs/ros.md): results equal to the dataset folder's.
add_test(NAME ros_bag_equals_dataset
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bag_equals_dataset.sh $<TARGET_FILE:lintel>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ros_bag_equals_dataset PROPERTIES TIMEOUT 300)
