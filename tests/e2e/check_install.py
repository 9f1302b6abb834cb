"""The plugin SDK, end to end: `cmake --install` of the build tree into a
temporary prefix, then the example examples/custom-force (a cross-wind
force) built against that prefix only, once with CMake (find_package +
jetspin_add_plugin) and once with pkg-config and a plain compiler line; the
INSTALLED jetspin (no JETSPIN_PLUGIN_PATH: it finds its built-in plugins
beside itself) runs the example's case with the plugin, and the trajectory
changes as the physics of the plugin says:

- the wind pushes the tip along +y, and over a short time T the drift
  matches the free-bead law y(T) = U T - ln(1 + c U T)/c with
  c = rho_a C_D / (pi rho a0) within a few percent (what is left over comes
  from the field stretching the tip's element, a l = sqrt(V l / pi) grows,
  and from the tilted element turning part of the axial forces along y; both
  grow with T, ~0.6 % at T = 10 us);
- the drag is quadratic (twice the wind, four times the drift) and odd
  (a reversed wind mirrors y exactly);
- with the wind off (wind = 0) y and z stay 0 and x is identical to a run
  without the plugin;
- the plugin's group Kw = C_D rho_a L0^3 / m0 in the log (internal units);
- a 1-D run is refused with the plugin's own message and exit status 2.
The example's own unit test runs through its ctest: it links the installed
plugin test kit (libjetspin_testkit, jetspin::testkit) and has no mock host
of its own; the same test is also built with pkg-config jetspin-testkit.
"""
import configparser
import glob
import json
import math
import os
import re
import shutil
import subprocess
from jstest import BIN, SRC, Tally, read_table, tmpdir

t = Tally()
work = tmpdir("install")
prefix = os.path.join(work, "prefix")
cmake = os.environ.get("JS_CMAKE", "cmake")
cc = os.environ.get("JS_CC", "cc")
env = dict(os.environ)
env.pop("JETSPIN_PLUGIN_PATH", None)  # the installed binary must do without
env.pop("jetspin_DIR", None)  # only -DCMAKE_PREFIX_PATH may find jetspin


def sh(cmd, cwd=None, extra_env=None, shell=False):
    e = dict(env)
    if extra_env:
        e.update(extra_env)
    p = subprocess.run(cmd, cwd=cwd, env=e, capture_output=True, text=True,
                       shell=shell)
    return p.returncode, p.stdout, p.stderr


# ---- 1. install -------------------------------------------------------------
code, out, err = sh([cmake, "--install", BIN, "--prefix", prefix])
if not t.check(code == 0, "cmake --install: %s%s" % (out[-2000:], err)):
    t.finish()

jetspin = os.path.join(prefix, "bin", "jetspin")
t.check(os.access(jetspin, os.X_OK), "installed binary %s" % jetspin)
for h in ("jetspin.h", "plugin.h", "jet.h", "units.h", "version.h",
          "testkit.h"):
    t.check(os.path.isfile(os.path.join(prefix, "include", "jetspin", h)),
            "installed header jetspin/%s" % h)
with open(os.path.join(prefix, "include", "jetspin", "version.h")) as f:
    version_h = f.read()
with open(os.path.join(BIN, "include", "jetspin", "version.h")) as f:
    t.check(f.read() == version_h, "installed version.h is the generated one")
abi_major = re.search(r"#define JS_ABI_MAJOR (\d+)", version_h)
js_version = re.search(r'#define JS_VERSION "([^"]+)"', version_h)
t.check(abi_major and js_version, "version.h defines JS_VERSION, JS_ABI_MAJOR")

pcs = glob.glob(os.path.join(prefix, "lib*", "**", "jetspin.pc"), recursive=True)
if not t.check(len(pcs) == 1, "one jetspin.pc under %s/lib*: %s" % (prefix, pcs)):
    t.finish()
pcdir = os.path.dirname(pcs[0])
libdir = os.path.dirname(pcdir)
t.check(pcdir == os.path.join(prefix, "lib", "pkgconfig"),
        "jetspin.pc in <prefix>/lib/pkgconfig (found %s)" % pcdir)
plugindir = os.path.join(libdir, "jetspin", "plugins")
builtins = sorted(os.path.basename(p) for p in
                  glob.glob(os.path.join(plugindir, "*.so")))
t.check("js_heun.so" in builtins and "js_viscoelastic.so" in builtins,
        "built-in plugins in %s: %s" % (plugindir, builtins))
for f in ("jetspinConfig.cmake", "jetspinConfigVersion.cmake"):
    t.check(os.path.isfile(os.path.join(libdir, "cmake", "jetspin", f)),
            "CMake package file %s" % f)

# ---- 2. pkg-config ------------------------------------------------------------
pkenv = {"PKG_CONFIG_PATH": pcdir}


def pkg(*args):
    code, out, err = sh(["pkg-config"] + list(args) + ["jetspin"],
                        extra_env=pkenv)
    t.check(code == 0, "pkg-config %s: %s" % (" ".join(args), err))
    return out.strip()


t.check(pkg("--cflags") == "-std=gnu11 -I" + os.path.join(prefix, "include"),
        "pkg-config --cflags gives the dialect (gnu11) and the installed include dir")
t.check(pkg("--libs") == "", "pkg-config --libs is empty (plugins link nothing)")
t.check(pkg("--variable=plugindir") == plugindir,
        "pkg-config plugindir = %s" % plugindir)
t.check(js_version and pkg("--modversion") == js_version.group(1),
        "pkg-config --modversion = JS_VERSION")
t.check(abi_major and pkg("--variable=abi_major") == abi_major.group(1),
        "pkg-config abi_major = JS_ABI_MAJOR")

# ---- 3. the example, built against the prefix only ----------------------------
# A copy, so that nothing can be found relative to the source tree and no
# build output lands in it; build/ inside it is where case.ini loads from.
example = os.path.join(work, "custom-force")
shutil.copytree(os.path.join(SRC, "examples", "custom-force"), example,
                ignore=shutil.ignore_patterns("build", "out"))
build = os.path.join(example, "build")
code, out, err = sh([cmake, "-S", example, "-B", build,
                     "-DCMAKE_PREFIX_PATH=" + prefix, "-DCMAKE_C_COMPILER=" + cc,
                     "-DCMAKE_C_FLAGS=-Werror",
                     "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"])
t.check(code == 0, "cmake configure of the example: %s%s" % (out[-2000:], err))
code, out, err = sh([cmake, "--build", build])
t.check(code == 0, "cmake build of the example: %s%s" % (out[-3000:], err))
so_cmake = os.path.join(build, "cross_wind.so")
if not t.check(os.path.isfile(so_cmake), "CMake built %s" % so_cmake):
    t.finish()
try:
    with open(os.path.join(build, "compile_commands.json")) as f:
        ccmd = json.load(f)[0]["command"]
except (OSError, ValueError, IndexError, KeyError) as e:
    ccmd = "(no compile_commands.json: %s)" % e
t.check(os.path.join(prefix, "include") in ccmd and
        os.path.join(SRC, "include") not in ccmd and BIN not in ccmd,
        "the CMake build compiles against the prefix only: %s" % ccmd)
t.check("-fvisibility=hidden" in ccmd, "jetspin_add_plugin hides symbols")

# the version file: same major release only
vc = os.path.join(work, "version-check")
os.makedirs(vc)
with open(os.path.join(vc, "CMakeLists.txt"), "w") as f:
    f.write("""cmake_minimum_required(VERSION 3.18)
project(version_check NONE)
find_package(jetspin 999 QUIET)
if(jetspin_FOUND)
  message(FATAL_ERROR "jetspin ${jetspin_VERSION} accepted for 999")
endif()
find_package(jetspin %s REQUIRED)
if(NOT COMMAND jetspin_add_plugin OR NOT TARGET jetspin::plugin)
  message(FATAL_ERROR "no jetspin_add_plugin or jetspin::plugin")
endif()
if(NOT JETSPIN_ABI_MAJOR STREQUAL "%s")
  message(FATAL_ERROR "JETSPIN_ABI_MAJOR ${JETSPIN_ABI_MAJOR}")
endif()
""" % (js_version.group(1) if js_version else "0",
       abi_major.group(1) if abi_major else "?"))
code, out, err = sh([cmake, "-S", vc, "-B", os.path.join(vc, "b"),
                     "-DCMAKE_PREFIX_PATH=" + prefix])
t.check(code == 0, "find_package(jetspin <this version>) works and "
        "find_package(jetspin 999) does not: %s%s" % (out[-2000:], err))

# the example's own unit test, on the installed test kit
t.check(os.path.isfile(os.path.join(libdir, "libjetspin_testkit.so")),
        "the test kit is installed in %s" % libdir)
with open(os.path.join(example, "test_cross_wind.c")) as f:
    test_src = f.read()
t.check("jetspin/testkit.h" in test_src and "js_host host" not in test_src
        and "struct js_ctx {" not in test_src,
        "the example's unit test uses the kit, no mock host of its own")
try:
    with open(os.path.join(build, "compile_commands.json")) as f:
        tcmd = [c["command"] for c in json.load(f)
                if c["file"].endswith("test_cross_wind.c")]
except (OSError, ValueError, KeyError) as e:
    tcmd = ["(no compile_commands.json: %s)" % e]
t.check(len(tcmd) == 1 and os.path.join(prefix, "include") in tcmd[0] and
        os.path.join(SRC, "include") not in tcmd[0],
        "the unit test compiles against the prefix only: %s" % tcmd)
# A sanitizer build installs a kit that needs the ASan runtime first in
# the programs linking it, which the example (built plainly) is not.
kit_env = None
kit_so = os.path.join(libdir, "libjetspin_testkit.so")
p = subprocess.run(["ldd", kit_so], capture_output=True, text=True)
if "libasan" in p.stdout:
    pre = [subprocess.run([cc, "-print-file-name=lib%s.so" % n], capture_output=True,
                          text=True).stdout.strip() for n in ("asan", "ubsan")]
    kit_env = {"LD_PRELOAD": " ".join(pre),
               "ASAN_OPTIONS": "detect_leaks=0:verify_asan_link_order=0"}
ctest = os.path.join(os.path.dirname(cmake), "ctest")
code, out, err = sh([ctest if os.path.isabs(ctest) else "ctest",
                     "--output-on-failure"], cwd=build, extra_env=kit_env)
t.check(code == 0 and "100% tests passed" in out,
        "the example's unit test: %s%s" % (out[-3000:], err))

pcbuild = os.path.join(work, "pc")
os.makedirs(pcbuild)
code, out, err = sh(["pkg-config", "--libs", "jetspin-testkit"],
                    extra_env=pkenv)
t.check(code == 0 and "-ljetspin_testkit" in out and
        "-L" + libdir in out,
        "pkg-config --libs jetspin-testkit: %s%s" % (out, err))
so_pc = os.path.join(pcbuild, "cross_wind.so")
line = ('%s $(pkg-config --cflags jetspin) -O2 -Wall -Wextra -Werror '
        '-fPIC -shared -fvisibility=hidden %s -o %s -lm'
        % (cc, os.path.join(example, "cross_wind.c"), so_pc))
code, out, err = sh(line, cwd=pcbuild, extra_env=pkenv, shell=True)
t.check(code == 0 and os.path.isfile(so_pc),
        "pkg-config build: %s\n%s%s" % (line, out, err))
test_pc = os.path.join(pcbuild, "test_cross_wind")
line = ('%s -std=c11 -O2 -Wall -Wextra -Werror %s -o %s '
        '$(pkg-config --cflags --libs jetspin-testkit) -lm'
        % (cc, os.path.join(example, "test_cross_wind.c"), test_pc))
code, out, err = sh(line, cwd=pcbuild, extra_env=pkenv, shell=True)
t.check(code == 0, "pkg-config build of the unit test: %s\n%s%s"
        % (line, out, err))
code, out, err = sh([test_pc, so_pc], cwd=pcbuild, extra_env=kit_env)
t.check(code == 0 and " 0 failed" in out,
        "the unit test (pkg-config build) on the pkg-config plugin: %s%s"
        % (out, err))

# one C dialect: a plugin using M_PI builds with the CMake package and with
# the pkg-config flags alike
pi = os.path.join(work, "pi")
os.makedirs(pi)
with open(os.path.join(pi, "pi_force.c"), "w") as f:
    f.write('''#include <math.h>
#include <jetspin/jetspin.h>
static int create(const js_host *h, js_ctx *c, const js_params *p, void **s)
{
	static double two_pi;
	two_pi = 2.0 * M_PI;
	*s = &two_pi;
	return JS_OK;
}
static int accel(void *s, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	return JS_OK;
}
static void destroy(void *s)
{
}
static const js_force_ops ops = {.create = create, .accel = accel,
				 .destroy = destroy};
static const js_plugin plugin = {
	.abi_major = JS_ABI_MAJOR, .abi_minor = JS_ABI_MINOR,
	.abi_flags = JS_ABI_FLAGS, .kind = JS_PLUGIN_FORCE, .name = "pi_force",
	.version = "1.0", .summary = "uses M_PI", .ops = &ops};
JS_PLUGIN_MODULE(&plugin)
''')
with open(os.path.join(pi, "CMakeLists.txt"), "w") as f:
    f.write('''cmake_minimum_required(VERSION 3.18)
project(pi_force C)
find_package(jetspin REQUIRED)
jetspin_add_plugin(pi_force pi_force.c)
''')
code, out, err = sh([cmake, "-S", pi, "-B", os.path.join(pi, "b"), "-DCMAKE_PREFIX_PATH=" + prefix,
                     "-DCMAKE_C_COMPILER=" + cc, "-DCMAKE_C_FLAGS=-Wall -Wextra -Werror "
                     "-Wno-unused-parameter"])
if code == 0:
    code, out, err = sh([cmake, "--build", os.path.join(pi, "b")])
t.check(code == 0, "a plugin using M_PI builds with the CMake package: %s%s" % (out[-2000:], err))
line = ('%s $(pkg-config --cflags jetspin) -O2 -Wall -Wextra -Werror -Wno-unused-parameter '
        '-fPIC -shared -fvisibility=hidden %s -o %s -lm'
        % (cc, os.path.join(pi, "pi_force.c"), os.path.join(pi, "pi_pc.so")))
code, out, err = sh(line, cwd=pi, extra_env=pkenv, shell=True)
t.check(code == 0, "a plugin using M_PI builds with the pkg-config flags: %s%s" % (out, err))

# ---- 4. the installed binary finds its built-in plugins -------------------------
code, out, err = sh([jetspin, "--list-plugins"], cwd=work)
t.check(code == 0, "installed jetspin --list-plugins: %s" % err)
paths = [os.path.realpath(m) for m in re.findall(r"\((/[^)]*\.so)\)", out)]
t.check(len(paths) >= 10 and all(p.startswith(os.path.realpath(plugindir))
                                 for p in paths),
        "every listed plugin comes from %s: %s" % (plugindir, paths[:5]))
for name in ("heun", "viscoelastic", "coulomb_direct", "fixed", "statdat"):
    t.check(re.search(r"\b%s\b" % name, out) is not None,
            "the installed jetspin lists %s" % name)
code, out, err = sh([jetspin, "--describe", "cross_wind"], cwd=work,
                    extra_env={"JETSPIN_PLUGIN_PATH": so_cmake})
t.check(code == 0 and "wind" in out and "cm s^-1" in out and "g cm^-3" in out,
        "--describe cross_wind shows its parameters with units: %s%s" % (out, err))

# ---- 5. runs of the example's case ----------------------------------------------
case = os.path.join(example, "case.ini")
with open(case) as f:
    case_text = f.read()
cfg = configparser.ConfigParser(inline_comment_prefixes=(";",),
                                comment_prefixes=(";", "#"))
cfg.read_string(case_text)
rho = float(cfg["jet"]["density_mass"])
a0 = float(cfg["jet"]["nozzle_radius"])
U = float(cfg["force.wind"]["wind"])
rho_a = float(cfg["force.wind"]["air_density"])
cd = float(cfg["force.wind"]["drag_coefficient"])
t.check(cfg["nozzle"]["plugin"] == "fixed" and U > 0,
        "case.ini: nozzle at rest, wind along +y")

# no wind section, no load: the same jet without the plugin
plain = os.path.join(example, "plain.ini")
with open(plain, "w") as f:
    drop = False
    for ln in case_text.splitlines(True):
        s = ln.strip()
        if s.startswith("["):
            drop = s == "[force.wind]"
        if not drop and not s.startswith("load"):
            f.write(ln)

T, PT = 1e-5, 1e-6  # s: the tip's element stretches by ~2 % by then


def run(name, ini, *sets):
    out = os.path.join(work, "out", name)
    args = [jetspin, "--config", ini, "--set", "run.final_time=%g" % T,
            "--set", "run.print_time=%g" % PT, "--set", "run.output_dir=" + out]
    for s in sets:
        args += ["--set", s]
    # from the example folder, as its README says: load = ./build/...
    code, so_out, err = sh(args, cwd=example)
    return code, so_out, err, out


def table(name, ini, *sets):
    code, so_out, err, out = run(name, ini, *sets)
    t.check(code == 0, "%s run: %s" % (name, err))
    try:
        header, rows = read_table(os.path.join(out, "statout.dat"))
    except OSError as e:
        t.check(False, "%s: %s" % (name, e))
        return None, so_out
    return {k: [r[header.index(k)] for r in rows] for k in header}, so_out


base, _ = table("plain", plain)
wind, log = table("wind", case)
pcw, _ = table("pkgconfig", case, "run.load=" + so_pc)
calm, _ = table("calm", case, "force.wind.wind=0")
rev, _ = table("reverse", case, "force.wind.wind=%r" % -U)
dbl, _ = table("double", case, "force.wind.wind=%r" % (2 * U))
if None in (base, wind, pcw, calm, rev, dbl):
    t.finish()

t.check("cross_wind [force.wind]" in log, "the run profile names the plugin")
t.check(all(v == 0.0 for v in base["y"] + base["z"]),
        "without the plugin the jet stays on the x axis")

# the law, for a free bead of the undeformed radius starting at rest
c = rho_a * cd / (math.pi * rho * a0)  # cm^-1
y_est = U * T - math.log1p(c * U * T) / c
vy_est = U - U / (1.0 + c * U * T)
y_tip, vy_tip = wind["y"][-1], wind["vy"][-1]
print("tip drift along y after %g s: %.6e cm; free-bead law %.6e cm (%+.2f %%)"
      % (T, y_tip, y_est, 100 * (y_tip / y_est - 1)))
t.check(y_tip > 0 and all(a <= b for a, b in zip(wind["y"], wind["y"][1:])),
        "the tip drifts steadily along +y")
t.check(abs(y_tip / y_est - 1) < 0.03,
        "drift %.6e cm vs the law %.6e cm (3 %%)" % (y_tip, y_est))
t.check(abs(vy_tip / vy_est - 1) < 0.03,
        "vy %.6e vs the law %.6e cm/s (3 %%)" % (vy_tip, vy_est))
t.check(all(v == 0.0 for v in wind["z"]), "the wind along y leaves z = 0")

t.check(all(abs(a - b) <= 1e-9 * abs(b) for a, b in zip(pcw["y"], wind["y"])),
        "the pkg-config build gives the same drift as the CMake build")
t.check(all(-a == b for a, b in zip(wind["y"], rev["y"])) and
        rev["x"] == wind["x"], "a reversed wind mirrors y exactly")
r4 = dbl["y"][-1] / y_tip
t.check(abs(r4 / 4 - 1) < 0.01, "twice the wind, %.4f times the drift (4)" % r4)
t.check(all(v == 0.0 for v in calm["y"] + calm["z"]), "wind = 0: y = z = 0")
t.check(calm["x"] == base["x"] and calm["vx"] == base["vx"],
        "wind = 0: x and vx identical to the run without the plugin")

# units: Kw = C_D rho_a L0^3 / m0, from the run log's internal units
m = {k: re.search(p, log) for k, p in
     (("L0", r"L0 = (\S+) cm"), ("m0", r"m0 = (\S+) g"), ("Kw", r"Kw\s+= (\S+)"))}
if t.check(all(m.values()), "the log shows L0, m0 and the group Kw"):
    L0, m0, kw = (float(m[k].group(1)) for k in ("L0", "m0", "Kw"))
    t.check(abs(kw / (cd * rho_a * L0 ** 3 / m0) - 1) < 1e-8,
            "Kw = %.10g = C_D rho_a L0^3 / m0" % kw)

code, so_out, err, out = run("one_d", case, "run.model=1d")
t.check(code == 2 and "[force.wind] cross_wind" in err and
        "needs run.model = 3d" in err,
        "a 1-D run is refused by the plugin (status %d): %s" % (code, err))
t.check(not os.path.exists(os.path.join(out, "statout.dat")),
        "the refused run wrote no statistics file")

if t.failed == 0:
    shutil.rmtree(work, ignore_errors=True)
t.finish()
