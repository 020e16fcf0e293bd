//! The Cortex-M4F firmware example (`examples/firmware`) under QEMU: its semihosting output
//! against the network on the host. Needs `qemu-system-arm` and the `thumbv7em-none-eabihf`
//! target, so it is ignored by default; `.ci/run` installs both and runs it with
//! `cargo test --test main -- --ignored firmware`.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use eqln_core::model::Model;

fn firmware_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/firmware")
}

fn build() -> std::path::PathBuf {
    let out = Command::new(env!("CARGO"))
        .args(["build", "--release"])
        .current_dir(firmware_dir())
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "building the firmware (rustup target add thumbv7em-none-eabihf):\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    firmware_dir().join("target/thumbv7em-none-eabihf/release/eqln-firmware")
}

/// Runs the image under QEMU, killing it after two minutes.
fn run_qemu(elf: &Path) -> String {
    let mut child = Command::new("qemu-system-arm")
        .args(["-cpu", "cortex-m4", "-machine", "mps2-an386", "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(elf)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("qemu-system-arm runs (apt-get install -y qemu-system-arm)");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(120) {
            child.kill().unwrap();
            panic!("the firmware did not finish within 120 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(
        status.success(),
        "firmware exit status {status}:\n{out}\n{err}"
    );
    out
}

/// `.text` size of the image and the sizes of the out-of-line functions whose names contain
/// `needle`, from `readelf`.
fn sizes(elf: &Path) -> (u64, Vec<(String, u64)>) {
    let sections = Command::new("readelf")
        .arg("-SW")
        .arg(elf)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&sections.stdout)
        .lines()
        .find(|l| l.contains(" .text "))
        .and_then(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let i = f.iter().position(|w| *w == ".text")?;
            u64::from_str_radix(f.get(i + 4)?, 16).ok()
        })
        .unwrap_or(0);
    let symbols = Command::new("readelf")
        .arg("-sW")
        .arg(elf)
        .output()
        .unwrap();
    let mut funcs = Vec::new();
    for l in String::from_utf8_lossy(&symbols.stdout).lines() {
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() >= 8 && f[3] == "FUNC" && (f[7].contains("eqln") || f[7].contains("aeabi")) {
            funcs.push((f[7].to_string(), f[2].parse().unwrap_or(0)));
        }
    }
    (text, funcs)
}

#[test]
#[ignore = "needs qemu-system-arm and the thumbv7em-none-eabihf target; .ci/run runs it"]
fn firmware_under_qemu_matches_the_host_network() {
    let elf = build();
    let out = run_qemu(&elf);
    assert!(out.contains("DONE"), "{out}");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/models");
    let phi1 = Model::load(&root.join("phi1.json")).unwrap();
    let phi3 = Model::load(&root.join("phi3.json")).unwrap();
    let mut checked = 0;
    let mut worst = std::collections::BTreeMap::<String, f64>::new();
    let mut outside = 0;
    for line in out.lines().filter(|l| l.starts_with("OUT ")) {
        let f: Vec<&str> = line.split_whitespace().collect();
        let (model, n) = match f[1] {
            "phi1" => (&phi1, 1),
            "phi3" => (&phi3, 3),
            other => panic!("unknown model {other}"),
        };
        let v: Vec<f64> = f[3..].iter().map(|x| x.parse().unwrap()).collect();
        let (gamma, t, y) = (&v[..n], v[n], &v[n + 1..]);
        let want = model.predict(gamma, t);
        let tol = if f[2].starts_with("f32") { 1e-5 } else { 1e-12 };
        let w = worst.entry(format!("{} {}", f[1], f[2])).or_insert(0.0);
        for (a, b) in want.iter().zip(y) {
            let err = (a - b).abs() / a.abs().max(1.0);
            *w = w.max(err);
            assert!(err <= tol, "{line}: network {a} ({err:e})");
        }
        outside += usize::from(!model.domain.in_training_box(gamma));
        checked += 1;
    }
    assert_eq!(checked, 5 * 9 * 4 + 5 * 9 * 2, "{out}");
    assert!(outside > 0, "some gammas lie outside the training range");
    eprintln!("firmware: {checked} results, {outside} outside the training box; worst relative deviation {worst:?}");
    let (text, funcs) = sizes(&elf);
    eprintln!("firmware .text: {text} bytes");
    for (name, size) in funcs {
        eprintln!("  {size:6} {name}");
    }
}
