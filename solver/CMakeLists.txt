# The arm-hand kinematic model, forward kinematics and Jacobians, and the paper's IK methods.
add_library(ph_solver arm_model.cpp kinematics.cpp ik.cpp shoulder_placement.cpp)
target_link_libraries(ph_solver PUBLIC ph_scores ph_core Eigen3::Eigen)
ph_target_defaults(ph_solver)
# The keyboard layout and the fingering fallback.
target_sources(ph_solver PRIVATE keyboard.cpp fingering.cpp fingering_cost.cpp)
# Key frames, key poses, the motion and its metrics (notes to motion).
target_sources(ph_solver PRIVATE key_frames.cpp key_poses.cpp key_poses_clearance.cpp motion.cpp motion_builder.cpp
                                 motion_metrics.cpp)
# The whole hand kept out of the keys it does not play (capsules around the bones).
target_sources(ph_solver PRIVATE hand_clearance.cpp)
target_sources(ph_solver PRIVATE thurstone.cpp thurstone_csv.cpp)
