"""test_tree.py - a four-leaf tree (tree_top.v around semiframe treegen's 2x2x1
netlist), one cocotbext-axi source per leaf with random pauses, the root into a sink
with random backpressure. Frames of 1x1 to 8x3 pixels back to back, each with its own
view (front bits) and mode; every root beat compared with the C model's tree
(sf_tree_pixel) and the root's tuser with {tag, root's front bit, mode, SOF}."""
import random

import cocotb
from cocotb.triggers import ClockCycles, RisingEdge

import bench
from sfmodel import Tree, tuser


@cocotb.test()
async def tree_frames(dut):
    rng = random.Random(bench.SEED + 1)
    tree = Tree(2, 2, 1)
    assert tree.nleaves == 4, f"2x2x1 has {tree.nleaves} leaves"
    leaves = [[] for _ in range(tree.nleaves)]
    want = []
    for k in range(120):
        fw, fh = rng.choice([(1, 1), (2, 2), (8, 3), (5, 1)])
        zmode = rng.randrange(2)
        front = tree.fronts(rng.randrange(2), rng.randrange(2), rng.randrange(2))
        px = [[bench.random_px(rng, zmode) for _ in range(fw * fh)] for _ in range(tree.nleaves)]
        for i in range(tree.nleaves):
            u = tuser(1, zmode, 0, k, bench.TAG_W, tree.leaf_path(i, front))
            leaves[i] += [(px[i][p], u if p == 0 else 0, int(p % fw == fw - 1)) for p in range(fw * fh)]
        for p in range(fw * fh):
            root = tree.pixel([px[i][p] for i in range(tree.nleaves)], front, zmode, bench.W, bench.ROUND)
            want.append((root, tuser(1, zmode, front[0], k, bench.TAG_W) if p == 0 else 0, int(p % fw == fw - 1)))
    await bench.start(dut)
    srcs = [bench.source(dut, f"l{i}_axis", rng, 0.25) for i in range(tree.nleaves)]
    snk = bench.sink(dut, rng, 0.25)
    for s, beats in zip(srcs, leaves):
        await bench.send(s, beats)  # queued at once: the sources then run on their own
    got = await bench.receive(snk, len(want), dut, 100000)
    await ClockCycles(dut.clk, 40)
    assert snk.empty(), "more root beats than the model's"
    bench.compare(got, want, "tree")
    assert all(s.idle() for s in srcs), "a leaf still holds beats"
    flags = (int(dut.stat_sync_err.value), int(dut.stat_drop.value))
    assert flags == (0, 0), f"tree: (stat_sync_err, stat_drop) = {flags} on clean frames"
