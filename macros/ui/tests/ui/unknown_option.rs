eqln_macros::traj!("../../generated/models/phi1.json", precision = f32, speed = fast);

fn main() {}
