rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data:
    recorder: moto_brake_eval/recorder
  duration:
    nanoseconds: 5122525214
  files:
  - duration:
      nanoseconds: 922171793
    message_count: 13
    path: fs_sosm_reference_steps_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797278042484141596
  - duration:
      nanoseconds: 899951027
    message_count: 10
    path: fs_sosm_reference_steps_1.mcap
    starting_time:
      nanoseconds_since_epoch: 1797278043506314063
  - duration:
      nanoseconds: 999824582
    message_count: 281
    path: fs_sosm_reference_steps_2.mcap
    starting_time:
      nanoseconds_since_epoch: 1797278044506671386
  - duration:
      nanoseconds: 999739513
    message_count: 4968
    path: fs_sosm_reference_steps_3.mcap
    starting_time:
      nanoseconds_since_epoch: 1797278045606514133
  - duration:
      nanoseconds: 900641181
    message_count: 3308
    path: fs_sosm_reference_steps_4.mcap
    starting_time:
      nanoseconds_since_epoch: 1797278046606578356
  - duration:
      nanoseconds: 0
    message_count: 1
    path: fs_sosm_reference_steps_5.mcap
    starting_time:
      nanoseconds_since_epoch: 1797278047606666810
  message_count: 8581
  relative_file_paths:
  - fs_sosm_reference_steps_0.mcap
  - fs_sosm_reference_steps_1.mcap
  - fs_sosm_reference_steps_2.mcap
  - fs_sosm_reference_steps_3.mcap
  - fs_sosm_reference_steps_4.mcap
  - fs_sosm_reference_steps_5.mcap
  ros_distro: jazzy
  starting_time:
    nanoseconds_since_epoch: 1797278042484141596
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 120
    topic_metadata:
      name: /clock
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: rosgraph_msgs/msg/Clock
      type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
  - message_count: 1200
    topic_metadata:
      name: /moto/brake_torque/front
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/BrakeTorqueCommand
      type_description_hash: RIHS01_7cb185fac946fb4df848878b2f5b1c153be1c43b982d50dac466e1633e99c7bd
  - message_count: 1200
    topic_metadata:
      name: /moto/brake_torque/rear
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/BrakeTorqueCommand
      type_description_hash: RIHS01_7cb185fac946fb4df848878b2f5b1c153be1c43b982d50dac466e1633e99c7bd
  - message_count: 1
    topic_metadata:
      name: /moto/controller_config/front
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: transient_local
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: std_msgs/msg/String
      type_description_hash: RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18
  - message_count: 1
    topic_metadata:
      name: /moto/controller_config/rear
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: transient_local
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: std_msgs/msg/String
      type_description_hash: RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18
  - message_count: 1200
    topic_metadata:
      name: /moto/controller_state/front
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/SlipControllerState
      type_description_hash: RIHS01_1c163cae13a66f9310cd52e218cd92606dcbe612e5673039955c3bd8598d42b0
  - message_count: 1200
    topic_metadata:
      name: /moto/controller_state/rear
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/SlipControllerState
      type_description_hash: RIHS01_1c163cae13a66f9310cd52e218cd92606dcbe612e5673039955c3bd8598d42b0
  - message_count: 2
    topic_metadata:
      name: /moto/slip_setpoint/front
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/SlipSetpoint
      type_description_hash: RIHS01_c222c15b70e3156314cc944f8a4053a6fc841b1bae29a6c26c6edda05fa2beb8
  - message_count: 2
    topic_metadata:
      name: /moto/slip_setpoint/rear
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/SlipSetpoint
      type_description_hash: RIHS01_c222c15b70e3156314cc944f8a4053a6fc841b1bae29a6c26c6edda05fa2beb8
  - message_count: 54
    topic_metadata:
      name: /moto/status
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: transient_local
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/SimulatorStatus
      type_description_hash: RIHS01_9614b82996fe8150f4a8ab8762106ac455d6837b1ab297e932a53e11cade228d
  - message_count: 1200
    topic_metadata:
      name: /moto/vehicle_speed
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/VehicleSpeed
      type_description_hash: RIHS01_98c51b3d610f07ff3ce158e439d2046719fa028cec3edba530c376b29123f7ac
  - message_count: 1201
    topic_metadata:
      name: /moto/vehicle_state
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/VehicleState
      type_description_hash: RIHS01_35104ca967389793db2f618f38e863db759d29d12e150ec325b1108e9a26805b
  - message_count: 1200
    topic_metadata:
      name: /moto/wheel_speeds
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: moto_brake_msgs/msg/WheelSpeeds
      type_description_hash: RIHS01_e9467e0b8272bb194418d0cf8c9d07bc5d7c2b5bedee3136e3536f5654a49a4b
  version: 9
