//! Serial-chain robot models: Model/Data split, URDF loading, the built-in Kinova Gen3,
//! forward kinematics, Jacobians and rigid-body dynamics (RNEA, CRBA, ABA, Coriolis).
