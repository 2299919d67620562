# lintel run on ROS 1 bags (docs/ros.md): results equal to the dataset folder's.
add_test(NAME ros_bag_equals_dataset
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bag_equals_dataset.sh $<TARGET_FILE:lintel>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ros_bag_equals_dataset PROPERTIES TIMEOUT 300)

# `lintel ros` live against roscore inside a loopback-only network namespace (~15 s).
add_test(NAME ros_live_node
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live_node.sh $<TARGET_FILE:lintel>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ros_live_node PROPERTIES TIMEOUT 180 LABELS ros)
