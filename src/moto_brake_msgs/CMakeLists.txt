cmake_minimum_required(VERSION 3.16)
project(moto_brake_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

# The ROS 2 Jazzy wheels from PyPI were built in a manylinux container: their exported
# *__rosidl_generator_py targets name /opt/python/cp311-cp311/... include dirs that do
# not exist here, and CMake refuses imported targets with missing include dirs.
# Repoint them at this build's Python and numpy. Nothing outside this package changes.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)
function(moto_brake_repoint_python_includes)
  foreach(dep ${ARGN})
    set(target "${dep}::${dep}__rosidl_generator_py")
    if(TARGET ${target})
      get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
      if(dirs AND "${dirs}" MATCHES "/opt/python/")
        set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
          "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
      endif()
    endif()
  endforeach()
endfunction()

# Let the generated Python extensions find this package's typesupport libraries without
# LD_LIBRARY_PATH, so our executables also run when started directly.
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/lib")

set(msg_files
  "msg/WheelSpeeds.msg"
  "msg/VehicleSpeed.msg"
  "msg/SlipSetpoint.msg"
  "msg/BrakeTorqueCommand.msg"
  "msg/SlipControllerState.msg"
  "msg/VehicleState.msg"
  "msg/SimulatorStatus.msg"
  "msg/ObserverProgress.msg"
  "msg/RiderDemand.msg"
)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${msg_files}
  DEPENDENCIES std_msgs
)

moto_brake_repoint_python_includes(std_msgs builtin_interfaces service_msgs type_description_interfaces)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
