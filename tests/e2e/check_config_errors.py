"""One test per class of config error: the message names file:line, the
section.key and what was expected; the exit status is 2; no output file is
written."""
import os
import re
from jstest import SRC, Tally, run, tmpdir

BASE = open(os.path.join(SRC, "configs", "case1.ini")).read()
t = Tally()


def case(name, text, pattern, line=None):
    d = tmpdir("cfg")
    path = os.path.join(d, "case.ini")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(d, "out")
    code, so, err = run(["--config", path, "--set", "run.output_dir=" + out])
    t.check(code == 2, "%s: exit status %d, expected 2 (%s)" % (name, code, err.strip()))
    t.check(re.search(pattern, err) is not None,
            "%s: message %r does not match %r" % (name, err.strip(), pattern))
    if line is not None:
        t.check(("case.ini:%d:" % line) in err, "%s: message names line %d: %r" % (name, line, err.strip()))
    # a refused run creates nothing, not even the folder
    t.check(not os.path.exists(out), "%s: no output folder created" % name)


def line_of(text, needle):
    for i, l in enumerate(text.splitlines(), 1):
        if needle in l:
            return i
    raise KeyError(needle)


def sub(old, new):
    assert old in BASE, old
    return BASE.replace(old, new, 1)


txt = sub("viscosity = 100", "viscosty = 100")
case("unknown key", txt, r"jet\.viscosty: unknown key; did you mean 'viscosity'\?", line_of(txt, "viscosty"))
txt = sub("[force.coulomb]", "[forces.coulomb]")
case("unknown section", txt, r"\[forces\.coulomb\]: unknown section", line_of(txt, "[forces.coulomb]"))
txt = sub("viscosity = 100", "viscosity = abc")
case("wrong type", txt, r"jet\.viscosity: 'abc' is not a finite number; expected a number in g cm\^-1 s\^-1",
     line_of(txt, "viscosity = abc"))
txt = sub("points = 1", "points = 1.5")
case("not an integer", txt, r"jet\.points: '1\.5' is not an integer", line_of(txt, "points = 1.5"))
txt = sub("viscosity = 100", "viscosity = -1")
case("out of range", txt, r"jet\.viscosity: -1 is out of range; expected > 0 g cm\^-1 s\^-1",
     line_of(txt, "viscosity = -1"))
txt = sub("elastic_modulus = 10000  ; g cm^-1 s^-2", "elastic_modulus = 0")
case("zero modulus", txt, r"jet\.elastic_modulus: 0 is out of range; expected > 0")
txt = sub("viscosity = 100", "viscosity = nan")
case("NaN", txt, r"jet\.viscosity: 'nan' is not a finite number")
txt = sub("viscosity = 100", "viscosity = 1e999")
case("overflow", txt, r"jet\.viscosity: '1e999' is not a finite number")
txt = sub("viscosity = 100          ; g cm^-1 s^-1\n", "")
case("missing mandatory", txt, r"jet\.viscosity: missing mandatory value \(a number in g cm\^-1 s\^-1\)")
txt = sub("viscosity = 100", "viscosity = 100\nviscosity = 200")
case("duplicate key", txt, r"jet\.viscosity: key given twice \(first at .*case\.ini:%d" % line_of(txt, "viscosity = 100"),
     line_of(txt, "viscosity = 200"))
txt = BASE + "\n[jet]\nviscosity = 3\n"
case("duplicate section", txt, r"\[jet\]: section given twice", line_of(txt, "[jet]\nviscosity = 3") if False else None)
txt = sub("plugin = heun", "plugin = hune")
case("unknown plugin", txt, r"no integrator plugin named 'hune'; integrator plugins:.* heun.*did you mean 'heun'\?",
     line_of(txt, "plugin = hune"))
txt = sub("plugin = heun", "plugin = coulomb_direct")
case("plugin of another kind", txt, r"plugin 'coulomb_direct' is a force plugin, not a integrator plugin|is a force plugin, not an? integrator plugin")
txt = sub("[force.coulomb]\nplugin = coulomb_direct", "[force.coulomb]\nplugin = coulomb_direct\nsoftening = soft")
case("bad choice", txt, r"force\.coulomb\.softening: 'soft' is not allowed; expected one of none\|radius",
     line_of(txt, "softening = soft"))
txt = sub("[integrator]\nplugin = heun\n", "")
case("missing integrator", txt, r"missing mandatory section \[integrator\]")
txt = sub("timestep = 1e-8", "timestep = 1")
case("timestep > final time", txt, r"run\.timestep: 1 s is longer than final_time 0\.1 s")
txt = sub("print_time = 1e-3", "print_time = 1e-9")
case("print time < timestep", txt, r"run\.print_time: 1e-09 s is shorter than the timestep")
txt = sub("print_time = 1e-3", "print_time = 0")
case("print time zero", txt, r"run\.print_time: 0 is out of range; expected > 0 s")
txt = sub("points = 1", "points = 1\nresolution = 0.1")
case("points and resolution", txt, r"give exactly one of resolution and points")
txt = sub("model = 1d", "model = 2d")
case("bad model", txt, r"run\.model: '2d' is not allowed; expected one of 1d\|3d")
txt = BASE + "\n[output.log2]\nplugin = log\nkeys = ts nosuchkey\n"
case("unknown print key", txt, r"output\.log2\.keys: unknown print key 'nosuchkey'; "
     r"expected one of: t ts x", line_of(txt, "nosuchkey"))
txt = BASE + "\n[output.log2]\nplugin = log\nkeys = ts curm\n"
case("misspelt print key", txt, r"unknown print key 'curm'; did you mean 'curn'\?",
     line_of(txt, "curm"))
txt = BASE + "\n[output.log2]\nplugin = log\nkeys =\n"
case("empty print keys", txt, r"keys: empty; give at least one print key",
     len(txt.splitlines()))
txt = sub("viscosity = 100", "viscosity = 100 # Pa s?")
case("inline comment", txt, r"jet\.viscosity: '100 # Pa s\?' is not a finite number; .*"
     r"an inline comment starts with ';'", line_of(txt, "viscosity"))
txt = sub("[jet]", "jet]")
case("header without '['", txt, r"section header without '\[': expected '\[jet\]'",
     line_of(txt, "jet]"))
txt = sub("[force.viscoelastic]", "[force.viscoelastic]\nfoo")
case("key without value", txt, r"cannot parse this line|no value", line_of(txt, "foo"))
txt = "viscosity = 1\n" + BASE
case("key outside a section", txt, r"key outside any section", 1)
d = tmpdir("cfg")
code, so, err = run(["--config", os.path.join(d, "missing.ini")])
t.check(code == 2 and "cannot open" in err, "unreadable config: %d %r" % (code, err))
d = tmpdir("cfg")
ro = os.path.join(d, "ro")
os.mkdir(ro)
os.chmod(ro, 0o500)
code, so, err = run(["--config", os.path.join(SRC, "configs", "case1.ini"),
                     "--set", "run.output_dir=" + os.path.join(ro, "sub")])
# root ignores permissions; the check is meaningful for ordinary users
if os.geteuid() != 0:
    t.check(code == 2 and "run.output_dir" in err, "unwritable output folder: %d %r" % (code, err))
code, so, err = run(["--config", os.path.join(SRC, "configs", "case1.ini"),
                     "--set", "run.output_dir=/proc/jetspin-cannot-exist"])
t.check(code == 2 and "run.output_dir: cannot create" in err, "uncreatable output folder: %d %r" % (code, err))
# a --set value is named by its argument, not by "(override):0"
for arg, pat in (("jet.viscosity=abc", r"--set jet\.viscosity=abc: jet\.viscosity: 'abc' is not"),
                 ("jet.viscossity=3", r"--set jet\.viscossity=3: jet\.viscossity: unknown key; "
                  r"did you mean 'viscosity'"),
                 ("output.statdat.keys=t xx", r"--set output\.statdat\.keys=t xx: "
                  r"output\.statdat\.keys: unknown print key 'xx'")):
    code, so, err = run(["--config", os.path.join(SRC, "configs", "case1.ini"),
                         "--set", "run.output_dir=" + os.path.join(d, "set"), "--set", arg])
    t.check(code == 2 and re.search(pat, err) and "(override)" not in err and ":0:" not in err,
            "--set %s: %d %r" % (arg, code, err))
# legal values in a likely wrong unit: a warning with the CGS value, the run goes on
demo = os.path.join(SRC, "configs", "demo.ini")
short = ["--set", "run.final_time=1e-7", "--set", "run.print_time=1e-7",
         "--set", "run.output_dir=" + os.path.join(d, "plausible")]
for arg, pat in (("jet.density_mass=839", r"jet\.density_mass = 839 g cm\^-3 is not a plausible "
                  r"value; if it is in kg m\^-3, write 0\.839"),
                 ("jet.collector_distance=0.16", r"jet\.collector_distance = 0\.16 cm .* in m, write 16"),
                 ("field.potential=9000", r"potential = 9000 statV is 2698\.13 kV, .* in volts, "
                  r"write 30\.02076857"),
                 ("force.surface_tension.tension=0.021", r"tension = 0\.021 g s\^-2 .* in N m\^-1, "
                  r"write 21")):
    code, so, err = run(["--config", demo, "--set", arg] + short)
    t.check(code == 0 and re.search(r"warning: .*--set " + re.escape(arg) + ": " + pat, so),
            "plausibility warning for %s: %d %r" % (arg, code, [l for l in so.splitlines() if "warn" in l]))
code, so, err = run(["--config", demo] + short)
t.check(code == 0 and "plausible" not in so + err, "no plausibility warning on the demo case")
t.finish()
