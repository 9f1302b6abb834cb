"""The command line: plugin listing and descriptions from the declared
tables, the generated config reference kept in sync with docs/, usage
errors with status 2."""
import os
from jstest import SRC, Tally, run

t = Tally()
code, so, err = run(["--list-plugins"])
for name in ("static_field", "coulomb_direct", "viscoelastic", "euler", "heun", "rk4",
             "fixed", "plane", "log", "statdat"):
    t.check(code == 0 and name in so, "--list-plugins lists %s" % name)
# README's layout names every plugin of each folder, and only those
import re as _re
readme = open(os.path.join(SRC, "README.md")).read()
layout = readme.split("## Layout", 1)[1].split("```")[1]
said = {}
for m in _re.finditer(r"^plugins/(\w+)/\s+(.*(?:\n {19}.*)*)", layout, _re.M):
    words = _re.sub(r"\([^)]*\)", "", m.group(2)).replace(",", " ").split()
    said[m.group(1)] = set(words)
found = {}
for line in so.splitlines():
    w = line.split()
    if len(w) >= 2 and not line.startswith(" "):
        found.setdefault(w[0] + "s", set()).add(w[1])
t.check(said == found, "README's layout lists the plugins of --list-plugins: README %r, found %r"
        % ({k: sorted(v - found.get(k, set())) for k, v in said.items()},
           {k: sorted(v - said.get(k, set())) for k, v in found.items()}))
code, so, err = run(["--describe", "viscoelastic"])
t.check(code == 0 and "yield_stress" in so and "g cm^-1 s^-2" in so, "--describe shows keys and units")
# units by CGS dimensions (tests/plugins/units_probe.c): the unit text in
# --describe and in messages, and the internal value s against the run's scales
import re
from jstest import BIN, tmpdir
probe = os.path.join(BIN, "tests", "badplugins", "tp_units_probe.so")
code, so, err = run(["--describe", "units_probe"], env={"JETSPIN_PLUGIN_PATH": probe})
t.check(code == 0 and "statC cm^-2 (g^1/2 cm^-1/2 s^-1)" in so and re.search(r"rate .* s\^-1", so),
        "--describe names a JS_DIM_CGS unit: %s%s" % (so, err))
pcase = ["--config", os.path.join(SRC, "configs", "case1.ini"), "--set", "run.load=" + probe,
         "--set", "force.b.plugin=units_probe", "--set", "run.final_time=1e-6",
         "--set", "run.print_time=1e-6"]
code, so, err = run(pcase + ["--set", "force.b.field=-1"])
t.check(code == 2 and "force.b.field: -1 is out of range; expected > 0 statC cm^-2 "
        "(g^1/2 cm^-1/2 s^-1)" in err, "a message names a JS_DIM_CGS unit: %r" % err)
code, so, err = run(pcase + ["--set", "force.b.field=2.5", "--set", "run.output_dir=" +
                             os.path.join(tmpdir("cli"), "probe")])
m = re.search(r"field (\S+) internal, rate (\S+) internal", so)
L0 = re.search(r"L0 = (\S+) cm", so)
t0 = re.search(r"t0 = (\S+) s", so)
q0 = re.search(r"q0 = (\S+) statC", so)
if t.check(code == 0 and m and L0 and t0 and q0, "units_probe run: %s%s" % (so[-2000:], err)):
    B = 2.5 / (float(q0.group(1)) / float(L0.group(1)) ** 2)
    t.check(abs(float(m.group(1)) / B - 1) < 1e-9, "field s = d L0^2 / q0: %s vs %.10g" % (m.group(1), B))
    t.check(abs(float(m.group(2)) / (250 * float(t0.group(1))) - 1) < 1e-9,
            "rate s = d t0: %s" % m.group(2))
code, so, err = run(["--describe", "jet"])
t.check(code == 0 and "collector_distance" in so, "--describe jet shows the core section")
code, so, err = run(["--describe", "hune"])
t.check(code == 2 and "did you mean 'heun'" in err, "--describe of a typo: %r" % err)
code, so, err = run(["--frobnicate"])
t.check(code == 2 and "unknown or incomplete argument" in err, "unknown option: %d %r" % (code, err))
code, so, err = run([])
t.check(code == 2 and "usage" in err, "no arguments prints usage")
code, so, err = run(["--version"])
t.check(code == 0 and so.startswith("jetspin "), "--version")
code, so, err = run(["--config-reference"])
ref = open(os.path.join(SRC, "docs", "config-reference.md")).read()
t.check(code == 0 and so == ref,
        "docs/config-reference.md is stale: regenerate it with "
        "'jetspin --config-reference > docs/config-reference.md'")
t.finish()
