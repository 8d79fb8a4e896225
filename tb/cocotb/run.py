"""run.py - build and run the cocotb benches under Icarus (cocotb_tools.runner).

usage: run.py BUILD_DIR TREE_NETLIST [--canary]

Runs test_chip (one sf_comp, W=16 ROUND=1 and W=8 ROUND=0) and test_tree (tree_top.v
around TREE_NETLIST, the 2x2x1 tree). Prints one PASS/FAIL line per run; with --canary
also runs test_chip with one expected pixel flipped (SF_COCOTB_CANARY=flip), which must
fail. Exit 0 when every line is PASS. SF_PY_LIB (the C model library) must be set.
"""
import os
import sys

from cocotb_tools.runner import get_results, get_runner

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def rtl():
    with open(os.path.join(ROOT, "rtl", "sf_comp.files")) as f:
        return [os.path.join(ROOT, "rtl", n.strip()) for n in f if n.strip() and not n.startswith("#")]


def run(build, top, sources, params, module, env, name):
    runner = get_runner("icarus")
    bdir = os.path.join(build, name)
    runner.build(sources=sources, hdl_toplevel=top, parameters=params, build_dir=bdir, always=True,
                 build_args=["-g2005"], log_file=os.path.join(bdir, "build.log"))
    xml = runner.test(hdl_toplevel=top, test_module=module, test_dir=HERE, build_dir=bdir,
                      extra_env=env, results_xml=os.path.join(bdir, "results.xml"),
                      log_file=os.path.join(bdir, "sim.log"))
    total, failed = get_results(xml)
    return total, failed, os.path.join(bdir, "sim.log")


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    build, netlist = sys.argv[1], sys.argv[2]
    canary = "--canary" in sys.argv[3:]
    os.makedirs(build, exist_ok=True)
    fails = 0
    cases = [
        ("chip-w16-r1", "sf_comp", rtl(), {"W": 16, "ROUND": 1, "TAG_W": 4}, "test_chip", {"SF_W": "16", "SF_ROUND": "1"}),
        ("chip-w8-r0", "sf_comp", rtl(), {"W": 8, "ROUND": 0, "TAG_W": 4}, "test_chip", {"SF_W": "8", "SF_ROUND": "0"}),
        ("tree-2x2x1", "tree_top", rtl() + [netlist, os.path.join(HERE, "tree_top.v")],
         {"W": 16, "ROUND": 1, "TAG_W": 4}, "test_tree", {"SF_W": "16", "SF_ROUND": "1"}),
    ]
    for name, top, srcs, params, module, env in cases:
        total, failed, log = run(build, top, srcs, params, module, env, name)
        ok = total > 0 and failed == 0
        fails += not ok
        print(f"{'PASS' if ok else 'FAIL'} cocotb-{name}: {total - failed} of {total} cocotb tests passed"
              f"{'' if ok else f' (log {log})'}")
    if canary:
        env = {"SF_W": "16", "SF_ROUND": "1", "SF_COCOTB_CANARY": "flip"}
        total, failed, log = run(build, "sf_comp", rtl(), {"W": 16, "ROUND": 1, "TAG_W": 4}, "test_chip", env,
                                 "chip-canary")
        with open(log, errors="replace") as f:
            why = [ln.strip() for ln in f if "model px" in ln]
        ok = total > 0 and failed == total and bool(why)
        fails += not ok
        print(f"{'PASS' if ok else 'FAIL'} cocotb-canary: with one expected pixel flipped {failed} of {total} "
              f"cocotb tests failed{', on the flipped beat: ' + why[0] if why else ' but not on the flipped beat'}")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
