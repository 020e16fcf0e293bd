eqln_macros::traj!("tests/ui/data/no-such-model.json");

fn main() {}
