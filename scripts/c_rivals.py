#!/usr/bin/env python3
"""Time eqln's generated C against the C a user would otherwise write from the same equation.

For each committed model (`generated/models/*.json`), the equation `eqln show --format sympy`
prints is turned into C three ways:

* SymPy's `ccode`, one expression per output, as printed;
* SymPy's `cse` and then `ccode` of each temporary and output (what SymPy's docs suggest for
  speed);
* CasADi's code generator (`casadi.Function(...).generate()`) on the same expression, built
  from CasADi's symbols.

Beside them: eqln's own `generated/c/<task>.c` (`traj`), and the transcendental floor, a
function that makes only the `exp`/`sin`/`cos`/… calls eqln's `traj` makes, on arguments that
change with t, so the table shows how much of each call is the calls it cannot avoid.

Every variant is its own translation unit, compiled with `cc -O2 -std=c99` and called through a
pointer from one harness, in 40 round-robin rounds of 10^6 calls per variant, each variant's
fastest round reported (as `cargo bench --bench interleaved` does), γ at the middle of the training
box, t from 0.37 in steps of 1e-12 (the generated-code benches' query). Before timing, every
variant is checked against eqln's `traj` at 11 times in [0, 1]. Instructions per call are
counted under valgrind's callgrind (100 001 calls less 1, over 100 000), which the machine's
load does not change.

Rivals are used for comparison only: needs `sympy` and `casadi` (`pip install sympy casadi`)
and a built `eqln` (`cargo build --release`). Usage: `python3 scripts/c_rivals.py [TASK...]`.
"""

import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EQLN = os.path.join(ROOT, "target", "release", "eqln")
TASKS = ["toy", "phi1", "phi2", "phi3", "phi4"]
CALLS = int(os.environ.get("CALLS", "1000000"))
ROUNDS = 40
HELPER_CALLS = {"eqln_sigmoid": "exp", "eqln_sech": "exp"}
TRANSCENDENTALS = ["exp", "sin", "cos", "tanh", "cosh", "sqrt", "log", "pow"]


def need(module):
    try:
        return __import__(module)
    except ImportError:
        sys.exit(f"SKIP: {module} is not installed (pip install {module}); this bench needs it")


sympy = need("sympy")
casadi = need("casadi")


def equation(task):
    """The model's outputs and inputs as SymPy expressions, from `eqln show --format sympy`."""
    model = os.path.join(ROOT, "generated", "models", f"{task}.json")
    script = subprocess.run(
        [EQLN, "show", model, "--format", "sympy"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    scope = {}
    exec(script, scope)  # the script eqln printed for this repository's own model
    with open(model) as f:
        box = json.load(f)["domain"]["training_box"]
    gamma = [0.5 * (lo + hi) for lo, hi in box]
    return scope["outputs"], scope["inputs"], gamma


def prologue(inputs, name):
    """A C function header binding the SymPy input names to `gamma[i]` and `t`."""
    *params, time = inputs
    lines = [f"void {name}(const double *gamma, double t, double *out) {{"]
    lines += [f"    const double {p} = gamma[{i}];" for i, p in enumerate(params)]
    if str(time) != "t":
        lines.append(f"    const double {time} = t;")
    return lines


def c_file(lines):
    """A C source of one function's lines; SymPy's `M_PI` and `M_SQRT2` need X/Open."""
    return "#define _XOPEN_SOURCE 700\n#include <math.h>\n" + "\n".join(lines) + "\n}\n"


def sympy_plain(outputs, inputs):
    lines = prologue(inputs, "sympy_plain")
    lines += [f"    out[{i}] = {sympy.ccode(e)};" for i, e in enumerate(outputs)]
    return c_file(lines)


def sympy_cse(outputs, inputs):
    temps, reduced = sympy.cse(outputs)
    lines = prologue(inputs, "sympy_cse")
    lines += [f"    const double {v} = {sympy.ccode(e)};" for v, e in temps]
    lines += [f"    out[{i}] = {sympy.ccode(e)};" for i, e in enumerate(reduced)]
    return c_file(lines)


def casadi_source(outputs, inputs, directory):
    """CasADi's generated C for the equation, and a wrapper with eqln's signature."""
    *params, time = inputs
    g = casadi.SX.sym("gamma", len(params))
    t = casadi.SX.sym("t")
    names = {str(p): g[i] for i, p in enumerate(params)}
    names[str(time)] = t
    functions = {
        "sin": casadi.sin,
        "cos": casadi.cos,
        "exp": casadi.exp,
        "tanh": casadi.tanh,
        "sqrt": casadi.sqrt,
        "sech": lambda x: 1 / casadi.cosh(x),
        "pi": casadi.pi,
    }
    f = sympy.lambdify(inputs, outputs, modules=[functions, "math"])
    expr = casadi.vertcat(*[casadi.SX(v) for v in f(*[names[str(s)] for s in inputs])])
    fn = casadi.Function("casadi_traj", [g, t], [expr])
    cwd = os.getcwd()
    os.chdir(directory)
    try:
        fn.generate("casadi_traj.c", {"with_header": True})
    finally:
        os.chdir(cwd)
    sz_arg, sz_res, sz_iw, sz_w = fn.sz_arg(), fn.sz_res(), fn.sz_iw(), fn.sz_w()
    wrapper = f"""#include "casadi_traj.h"
void casadi_wrapped(const double *gamma, double t, double *out) {{
    const casadi_real *arg[{max(sz_arg, 2)}] = {{gamma, &t}};
    casadi_real *res[{max(sz_res, 1)}] = {{out}};
    casadi_int iw[{max(sz_iw, 1)}];
    casadi_real w[{max(sz_w, 1)}];
    casadi_traj(arg, res, iw, w, 0);
}}
"""
    return wrapper


def eqln_source(task):
    with open(os.path.join(ROOT, "generated", "c", f"{task}.c")) as f:
        return f.read()


def calls_of(task):
    """The transcendental calls in eqln's `traj`, in order, each with the index of its argument
    (calls on the same temporary share one, as `sin` and `cos` of one angle do)."""
    body = eqln_source(task).split("void traj(", 1)[1].split("\n}\n", 1)[0]
    names = "|".join(["eqln_\\w+"] + TRANSCENDENTALS)
    found = re.findall(r"\b(" + names + r")\(([^()]*)\)", body)
    args = {}
    # eqln's helpers make one libm call each: the logistic and sech one `exp`.
    return [(HELPER_CALLS.get(c, c), args.setdefault(a, len(args))) for c, a in found]


def floor_source(calls, outputs):
    """Only the calls, each on an argument that changes with t; calls that share an argument
    in eqln's code share one here, so the compiler may pair them (`sincos`) in both."""
    lines = ["#include <math.h>", "void floor_calls(const double *gamma, double t, double *out) {"]
    lines.append("    double acc = 0.0;")
    arguments = sorted({a for _, a in calls})
    for a in arguments:
        lines.append(f"    const double a{a} = 0.5 + {0.1 * (a + 1):.1f} * t;")
    for c, a in calls:
        call = f"{c}(a{a}, 1.5)" if c == "pow" else f"{c}(-a{a})" if c == "exp" else f"{c}(a{a})"
        lines.append(f"    acc += {call};")
    lines += [f"    out[{i}] = acc;" for i in range(outputs)]
    lines.append("}")
    return "\n".join(lines) + "\n"


HARNESS = r"""#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
typedef void (*fn)(const double *, double, double *);
void traj(const double *, double, double *);
void sympy_plain(const double *, double, double *);
void sympy_cse(const double *, double, double *);
void casadi_wrapped(const double *, double, double *);
void floor_calls(const double *, double, double *);
static double now(void) { struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec * 1e9 + ts.tv_nsec; }
int main(int argc, char **argv) {
    static const double g[] = {GAMMA};
    const int d = OUTPUTS;
    fn variants[] = {traj, sympy_plain, sympy_cse, casadi_wrapped, floor_calls};
    const char *names[] = {"eqln", "sympy", "sympy_cse", "casadi", "floor"};
    volatile double sink = 0.0;
    double y[8], r[8];
    int v, k, rep; long i;
    if (argc == 3) {
        /* One variant, a given number of calls: for counting instructions under callgrind. */
        long calls = atol(argv[2]);
        double t = 0.37;
        v = atoi(argv[1]);
        for (i = 0; i < calls; i++) { variants[v](g, t, y); sink += y[0] + y[d - 1]; t += 1e-12; }
        return sink == 12345.0;
    }
    for (v = 1; v < 4; v++) {
        double worst = 0.0;
        for (k = 0; k <= 10; k++) {
            double t = k / 10.0;
            traj(g, t, r); variants[v](g, t, y);
            for (i = 0; i < d; i++) {
                double e = fabs(y[i] - r[i]) / fmax(1.0, fabs(r[i]));
                if (e > worst) worst = e;
            }
        }
        printf("check %s %.3g\n", names[v], worst);
    }
    /* Round-robin batches, each variant's fastest kept: interference only adds time, and every
       variant gets the same quiet moments. */
    double best[5] = {1e300, 1e300, 1e300, 1e300, 1e300};
    for (rep = 0; rep < ROUNDS; rep++) {
        for (v = 0; v < 5; v++) {
            double t = 0.37, t0 = now(), dt;
            for (i = 0; i < CALLS; i++) { variants[v](g, t, y); sink += y[0] + y[d - 1]; t += 1e-12; }
            dt = (now() - t0) / CALLS; if (dt < best[v]) best[v] = dt;
        }
    }
    for (v = 0; v < 5; v++) printf("time %s %.2f\n", names[v], best[v]);
    return sink == 12345.0;
}
"""


VARIANTS = ["eqln", "sympy", "sympy_cse", "casadi", "floor"]


def instructions(binary, variant):
    """Instructions per call of one variant under valgrind's callgrind: 100 001 calls less
    one, divided by 100 000, so start-up does not count (the loop's bookkeeping does)."""

    def total(calls):
        with tempfile.NamedTemporaryFile() as out:
            subprocess.run(
                ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out.name}", binary,
                 str(variant), str(calls)],
                check=True,
                capture_output=True,
            )
            report = subprocess.run(
                ["callgrind_annotate", out.name], check=True, capture_output=True, text=True
            ).stdout
        line = next(l for l in report.splitlines() if "PROGRAM TOTALS" in l)
        return int(line.split()[0].replace(",", ""))

    if subprocess.run(["which", "valgrind"], capture_output=True).returncode != 0:
        return None
    return (total(100_001) - total(1)) // 100_000


def run(task):
    outputs, inputs, gamma = equation(task)
    with tempfile.TemporaryDirectory() as d:
        sources = {
            "eqln.c": eqln_source(task),
            "sympy_plain.c": sympy_plain(outputs, inputs),
            "sympy_cse.c": sympy_cse(outputs, inputs),
            "casadi_wrapped.c": casadi_source(outputs, inputs, d),
            "floor.c": floor_source(calls_of(task), len(outputs)),
            "harness.c": HARNESS.replace("GAMMA", ", ".join(repr(x) for x in gamma))
            .replace("OUTPUTS", str(len(outputs)))
            .replace("CALLS", str(CALLS))
            .replace("ROUNDS", str(ROUNDS)),
        }
        for name, text in sources.items():
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
        with open(os.path.join(ROOT, "generated", "c", f"{task}.h")) as f:
            header = f.read()
        with open(os.path.join(d, f"{task}.h"), "w") as f:
            f.write(header)
        objects = []
        for name in list(sources) + ["casadi_traj.c"]:
            obj = os.path.join(d, name.replace(".c", ".o"))
            subprocess.run(
                ["cc", "-O2", "-std=c99", "-I", d, "-c", os.path.join(d, name), "-o", obj],
                check=True,
            )
            objects.append(obj)
        binary = os.path.join(d, "bench")
        subprocess.run(["cc", "-O2", *objects, "-o", binary, "-lm"], check=True)
        text = subprocess.run([binary], check=True, capture_output=True, text=True).stdout
        counts = {name: instructions(binary, v) for v, name in enumerate(VARIANTS)}
    checks = dict(line.split()[1:] for line in text.splitlines() if line.startswith("check"))
    times = {
        k: float(v)
        for k, v in (line.split()[1:] for line in text.splitlines() if line.startswith("time"))
    }
    return calls_of(task), checks, times, counts


def main():
    tasks = sys.argv[1:] or TASKS
    rows = [run(task) + (task,) for task in tasks]
    print("ns per call, fastest of 40 interleaved rounds:\n")
    print("| task | eqln | SymPy `ccode` | SymPy `cse` + `ccode` | CasADi | calls alone |")
    print("|---|---|---|---|---|---|")
    for calls, _, t, _, task in rows:
        called = ", ".join(c for c, _ in calls) or "none"
        cells = " | ".join(f"{t[v]:.2f}" for v in VARIANTS)
        print(f"| {task} | {cells} ({called}) |")
    print("\ninstructions per call (callgrind):\n")
    print("| task | eqln | SymPy `ccode` | SymPy `cse` + `ccode` | CasADi | calls alone |")
    print("|---|---|---|---|---|---|")
    for _, _, _, n, task in rows:
        cells = " | ".join("n/a" if n[v] is None else str(n[v]) for v in VARIANTS)
        print(f"| {task} | {cells} |")
    print()
    for _, checks, _, _, task in rows:
        worst = max(float(v) for v in checks.values())
        print(f"{task}: largest relative difference of a rival from eqln's traj {worst:.2g}")


if __name__ == "__main__":
    main()
