eqln_macros::traj!("tests/ui/data/incomplete-model.json");

fn main() {}
