// A folder, not a file.
eqln_macros::traj!("tests/ui/data");

fn main() {}
