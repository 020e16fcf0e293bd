//! eqln's generated code in a Cortex-M4F control loop: QEMU's `mps2-an386` board, a 1 kHz
//! SysTick, results over semihosting.
//!
//! Two routes bring the models in: Φ1 from `eqln-generated` (files written by `eqln-export`
//! and `include!`d), Φ3 through the `eqln_macros::traj!` proc-macro. For each gamma — inside
//! the training range and outside it — the loop runs one motion of 1 001 ticks (t from 0 to
//! 1 s), computing every variant at every tick, and prints every 125th tick as
//! `OUT <model> <variant> <gamma…> <t> <outputs…>`. The host test (`tests/firmware.rs` of the
//! `eqln` crate) compares those lines with the network.
//!
//! Run: `cargo run --release` in this folder (needs `qemu-system-arm` and the
//! `thumbv7em-none-eabihf` target). Features `f64` and `f32` (both by default) select the
//! variants, so that each one's image size can be measured alone.

#![no_std]
#![no_main]

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use eqln_generated::phi1;

/// Φ3 in single precision with built-in math, expanded at compile time.
#[cfg(feature = "f32")]
mod phi3_f32 {
    eqln_macros::traj!(
        "../../generated/models/phi3.json",
        precision = f32,
        math = builtin
    );
}

/// Φ3 in double precision with built-in math, expanded at compile time.
#[cfg(feature = "f64")]
mod phi3_f64 {
    eqln_macros::traj!("../../generated/models/phi3.json", math = builtin);
}

/// The board's core clock: 25 MHz.
const CORE_HZ: u32 = 25_000_000;
/// Ticks per motion (t = tick / 1000 s).
const TICKS: u32 = 1000;
/// Print every this many ticks.
const PRINT_EVERY: u32 = 125;

// Out-of-line wrappers, so that each variant's code has a symbol whose size can be read.
#[cfg(feature = "f64")]
#[inline(never)]
fn phi1_f64(g: &[f64; 1], t: f64) -> [f64; 3] {
    phi1::f64_builtin::traj(g, t)
}

#[cfg(feature = "f32")]
#[inline(never)]
fn phi1_f32(g: &[f32; 1], t: f32) -> [f32; 3] {
    phi1::f32_builtin::traj(g, t)
}

#[cfg(feature = "f64")]
#[inline(never)]
fn phi3_f64(g: &[f64; 3], t: f64) -> [f64; 3] {
    phi3_f64::traj(g, t)
}

#[cfg(feature = "f32")]
#[inline(never)]
fn phi3_f32(g: &[f32; 3], t: f32) -> [f32; 3] {
    phi3_f32::traj(g, t)
}

#[entry]
fn main() -> ! {
    let mut syst = match cortex_m::Peripherals::take() {
        Some(p) => p.SYST,
        None => exit(debug::EXIT_FAILURE),
    };
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(CORE_HZ / 1000 - 1);
    syst.clear_current();
    syst.enable_counter();
    phi1_motions(&mut syst);
    phi3_motions(&mut syst);
    hprintln!("DONE");
    exit(debug::EXIT_SUCCESS)
}

/// Φ1's motions, one tick per SysTick wrap.
// Without either feature the image holds the loop alone: the baseline for code sizes.
#[cfg_attr(not(all(feature = "f64", feature = "f32")), allow(unused_variables))]
fn phi1_motions(syst: &mut SYST) {
    // Φ1 trained on g1 in [0.155, 0.33]; the feature range is [0.085, 0.4].
    for g1 in [0.085, 0.2, 0.3, 0.4, 0.5] {
        hprintln!(
            "MOTION phi1 {:?} in_training_domain={}",
            g1,
            phi1::f32_builtin::Traj::in_training_domain(&[g1 as f32])
        );
        #[cfg(feature = "f64")]
        let (g, motion) = ([g1], phi1::f64_builtin::Traj::new(&[g1]));
        #[cfg(feature = "f32")]
        let (g32, motion32) = ([g1 as f32], phi1::f32_builtin::Traj::new(&[g1 as f32]));
        for tick in 0..=TICKS {
            while !syst.has_wrapped() {}
            let t = f64::from(tick) / f64::from(TICKS);
            let print = tick % PRINT_EVERY == 0;
            #[cfg(feature = "f64")]
            {
                let (a, b) = (phi1_f64(&g, t), motion.eval(t));
                if print {
                    hprintln!(
                        "OUT phi1 f64_builtin {:?} {:?} {:?} {:?} {:?}",
                        g1,
                        t,
                        a[0],
                        a[1],
                        a[2]
                    );
                    hprintln!(
                        "OUT phi1 f64_builtin_eval {:?} {:?} {:?} {:?} {:?}",
                        g1,
                        t,
                        b[0],
                        b[1],
                        b[2]
                    );
                }
            }
            #[cfg(feature = "f32")]
            {
                let (c, d) = (phi1_f32(&g32, t as f32), motion32.eval(t as f32));
                if print {
                    hprintln!(
                        "OUT phi1 f32_builtin {:?} {:?} {:?} {:?} {:?}",
                        g1,
                        t,
                        c[0],
                        c[1],
                        c[2]
                    );
                    hprintln!(
                        "OUT phi1 f32_builtin_eval {:?} {:?} {:?} {:?} {:?}",
                        g1,
                        t,
                        d[0],
                        d[1],
                        d[2]
                    );
                }
            }
        }
    }
}

/// Φ3's motions, one tick per SysTick wrap.
#[cfg_attr(not(all(feature = "f64", feature = "f32")), allow(unused_variables))]
fn phi3_motions(syst: &mut SYST) {
    // Φ3 trained on g1 in [0.155, 0.295], g2 in [-0.5375, -0.4125], g3 in [-0.15, -0.05]; the
    // feature box is g1 in [0.085, 0.365], g2 in [-0.6, -0.35], g3 in [-0.2, 0].
    for g in [
        [0.2, -0.45, -0.1],
        [0.155, -0.5375, -0.15],
        [0.085, -0.6, -0.2],
        [0.365, -0.35, 0.0],
        [0.4, -0.3, 0.05],
    ] {
        hprintln!("MOTION phi3 {:?}", g);
        for tick in 0..=TICKS {
            while !syst.has_wrapped() {}
            let t = f64::from(tick) / f64::from(TICKS);
            let print = tick % PRINT_EVERY == 0;
            #[cfg(feature = "f64")]
            {
                let a = phi3_f64(&g, t);
                if print {
                    hprintln!(
                        "OUT phi3 f64_builtin {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                        g[0],
                        g[1],
                        g[2],
                        t,
                        a[0],
                        a[1],
                        a[2]
                    );
                }
            }
            #[cfg(feature = "f32")]
            {
                let c = phi3_f32(&[g[0] as f32, g[1] as f32, g[2] as f32], t as f32);
                if print {
                    hprintln!(
                        "OUT phi3 f32_builtin {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                        g[0],
                        g[1],
                        g[2],
                        t,
                        c[0],
                        c[1],
                        c[2]
                    );
                }
            }
        }
    }
}

fn exit(code: debug::ExitStatus) -> ! {
    debug::exit(code);
    // Not reached under QEMU; on a real board without a debugger, stay here.
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    exit(debug::EXIT_FAILURE)
}
