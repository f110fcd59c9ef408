cmake_minimum_required(VERSION 3.10)
project(dynamic_kick)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS
  roscpp rospy message_generation std_msgs std_srvs geometry_msgs sensor_msgs trajectory_msgs
  visualization_msgs nav_msgs actionlib actionlib_msgs dynamic_reconfigure kdl_parser)
find_package(orocos_kdl REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 REQUIRED)
# FCL 0.7 (the legs' self-collision). Its config sets FCL_INCLUDE_DIRS / FCL_LIBRARIES (the target
# fcl); catkin_package(DEPENDS fcl) looks for the lower-case names.
find_package(fcl REQUIRED)
set(fcl_INCLUDE_DIRS ${FCL_INCLUDE_DIRS})
set(fcl_LIBRARIES ${FCL_LIBRARIES})

catkin_python_setup()

add_message_files(FILES FootPressure.msg LegPoses.msg SupportState.msg KickDebug.msg)
add_service_files(FILES CheckTrajectory.srv ResetSim.srv PushRobot.srv)
add_action_files(FILES Kick.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs trajectory_msgs)

# Must come before catkin_package().
generate_dynamic_reconfigure_options(cfg/DynamicKick.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES dynamic_kick_ik
  CATKIN_DEPENDS roscpp rospy message_runtime std_msgs std_srvs geometry_msgs sensor_msgs trajectory_msgs
    visualization_msgs nav_msgs actionlib actionlib_msgs dynamic_reconfigure kdl_parser
  DEPENDS fcl orocos_kdl)

include_directories(include ${catkin_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# ---- Inverse kinematics: one library, a roscpp node and a Python binding around it ----
add_library(dynamic_kick_ik src/leg_ik.cpp src/self_collision.cpp src/trajectory_check.cpp)
target_link_libraries(dynamic_kick_ik ${catkin_LIBRARIES} ${orocos_kdl_LIBRARIES} ${fcl_LIBRARIES})
set_target_properties(dynamic_kick_ik PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(ik_node src/ik_node.cpp)
add_dependencies(ik_node ${PROJECT_NAME}_generate_messages_cpp)
target_link_libraries(ik_node dynamic_kick_ik ${catkin_LIBRARIES})

# The binding lands inside the devel space's dynamic_kick Python package: dynamic_kick._leg_ik.
# pybind11_add_module's steps spelt out (a Python extension module, hidden symbols, the extension's
# suffix, stripped), so that catkin_lint sees the target.
add_library(_leg_ik MODULE src/ik_binding.cpp)
target_link_libraries(_leg_ik PRIVATE dynamic_kick_ik pybind11::module pybind11::lto Python3::Module)
pybind11_extension(_leg_ik)
set_target_properties(_leg_ik PROPERTIES CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
if(NOT CMAKE_BUILD_TYPE MATCHES "Debug|RelWithDebInfo")
  pybind11_strip(_leg_ik)
endif()

# rosrun dynamic_kick ik_benchmark [--urdf F] [--robot-yaml F] [--poses N] [--rounds N]: both-leg solve times
add_executable(ik_benchmark src/ik_benchmark.cpp)
target_link_libraries(ik_benchmark dynamic_kick_ik)
target_compile_definitions(ik_benchmark PRIVATE
  DYNAMIC_KICK_URDF="${PROJECT_SOURCE_DIR}/urdf/kid_humanoid.urdf"
  DYNAMIC_KICK_ROBOT_YAML="${PROJECT_SOURCE_DIR}/urdf/kid_humanoid.yaml")
install(TARGETS ik_benchmark RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- Install ----
# every file of scripts/ (test/unit/test_install.py checks that none is missing from this list)
catkin_install_python(PROGRAMS
  scripts/base_footprint_publisher
  scripts/fake_robot
  scripts/kick_benchmark
  scripts/kick_demo
  scripts/kick_node
  scripts/make_robot_yaml
  scripts/perf_benchmark
  scripts/reach_benchmark
  scripts/record_animation_kick
  scripts/sim_benchmark
  scripts/sim_node
  scripts/soak_test
  scripts/stabilizer_benchmark
  scripts/tune_stabilizer
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS dynamic_kick_ik ik_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS _leg_ik LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
# the files, not the links: in the workspace the package folder is links to the repository (Makefile),
# and install(DIRECTORY) copies a link as a link (catkin_lint cannot follow REALPATH: hence the pragma)
foreach(dir launch urdf cfg)
  get_filename_component(real_dir ${PROJECT_SOURCE_DIR}/${dir} REALPATH)
  #catkin_lint: ignore_once external_directory
  install(DIRECTORY ${real_dir}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/${dir})
endforeach()
# catkin_package() installs package.xml as it finds it, a link into the repository: the file instead
# (DESTDIR honoured as file(INSTALL) does)
get_filename_component(PACKAGE_XML_FILE ${PROJECT_SOURCE_DIR}/package.xml REALPATH)
#catkin_lint: ignore_once env_var
install(CODE "
  set(xml \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/package.xml\")
  if(IS_SYMLINK \"\${xml}\")
    file(REMOVE \"\${xml}\")
    file(COPY \"${PACKAGE_XML_FILE}\" DESTINATION \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}\")
  endif()")

# ---- Tests (Python unit tests run through pytest by tools/run_tests) ----
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_leg_ik test/gtest/test_leg_ik.cpp)
  target_link_libraries(test_leg_ik dynamic_kick_ik ${catkin_LIBRARIES})
  target_compile_definitions(test_leg_ik PRIVATE
    DYNAMIC_KICK_URDF="${PROJECT_SOURCE_DIR}/urdf/kid_humanoid.urdf")
  catkin_add_gtest(test_self_collision test/gtest/test_self_collision.cpp)
  target_link_libraries(test_self_collision dynamic_kick_ik ${catkin_LIBRARIES})
  target_compile_definitions(test_self_collision PRIVATE
    DYNAMIC_KICK_URDF="${PROJECT_SOURCE_DIR}/urdf/kid_humanoid.urdf")
  # CONFIGURE_DEPENDS: a new .test file is picked up by the next build, not only by a fresh cmake
  file(GLOB ROSTESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/rostest/*.test)
  foreach(t ${ROSTESTS})
    add_rostest(${t})
  endforeach()
  # The timer-drive rostest runs on the wall clock, as on a robot: it runs after every other test,
  # alone (a lockstep simulation beside it on two cores starves its real-time loop: CI failed it so).
  set(wall_clock_test _run_tests_${PROJECT_NAME}_rostest_test_rostest_timer_drive.test)
  add_dependencies(${wall_clock_test} _run_tests_${PROJECT_NAME}_gtest)
  foreach(t ${ROSTESTS})
    get_filename_component(n ${t} NAME)
    if(NOT n STREQUAL "timer_drive.test")
      add_dependencies(${wall_clock_test} _run_tests_${PROJECT_NAME}_rostest_test_rostest_${n})
    endif()
  endforeach()
endif()
