//! Route 1: `include!` a file written by `eqln-export` (the README's example).
//!
//! `eqln-export models/phi1.json --lang rust --precision f32 --math builtin -o src/code/phi1_f32_builtin.rs`

// Only part of the generated API is used here.
#[allow(dead_code)]
mod phi1 {
    include!("../src/code/phi1_f32_builtin.rs");
}

fn main() {
    let motion = phi1::Traj::new(&[0.24]);
    let [x, y, z] = motion.eval(0.5);
    println!("phi1 at g1 = 0.24, t = 0.5: x = {x}, y = {y}, z = {z}");
}
