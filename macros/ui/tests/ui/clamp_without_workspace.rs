eqln_macros::traj!("../../generated/models/toy.json", clamp);

fn main() {}
