robot_model_type: [nav2]
laser_model_type: {a: 1}
