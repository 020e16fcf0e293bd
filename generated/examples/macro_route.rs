//! Route 2: the `eqln_macros::traj!` proc-macro reads the model at compile time (the README's
//! example); the crate rebuilds when the model file changes.

mod phi1 {
    eqln_macros::traj!("models/phi1.json", precision = f32, math = builtin);
}

fn main() {
    let motion = phi1::Traj::new(&[0.24]);
    let [x, y, z] = motion.eval(0.5);
    println!("phi1 at g1 = 0.24, t = 0.5: x = {x}, y = {y}, z = {z}");
}
