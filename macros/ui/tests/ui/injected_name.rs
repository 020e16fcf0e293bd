// A model whose output name would close a comment in generated code is refused at load.
eqln_macros::traj!("tests/ui/data/injected-name.json");

fn main() {}
