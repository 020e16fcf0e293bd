eqln_macros::traj!("../../generated/models/phi1.json", math = libm);

fn main() {}
