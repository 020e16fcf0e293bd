eqln_macros::traj!("tests/ui/data/bad-syntax.json");

fn main() {}
