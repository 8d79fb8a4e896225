#!/usr/bin/env python3
"""rc2spef.py [--cap-scale K] NETLIST.v ROUTED.rc OUT.spef — qrouter's extracted RC trees as SPEF.

qrouter (write_delays, qflow's route step) writes one line per routed net:
    <net> <ndrivers> <driver pin>... <nreceivers> <node>
    node := "(" R C [receiver pin] { [","] node } ")"
R (ohm) is the wire resistance from the parent node, C (pF) the wire capacitance at the
node; pins are "INST/PIN" or "PIN/<port>". qflow's own converter (rc2dly) writes a SPEF
whose internal node names OpenSTA cannot resolve and whose capacitance unit is wrong, so
this one writes the trees directly: every net a *D_NET with its driver, receivers, node
capacitances and segment resistances.

Net names: the .rc has the DEF's (Yosys) names, e.g. "g_cmul[0].u_mul.y[6_bF$buf2]", which
blif2Verilog wrote into the netlist with each of [ ] . $ replaced by _; the chip's ports keep
their names ("s_axis_a_tdata[3]"). Every net must exist in the netlist, or this fails.

qrouter names a branch end that reaches no new pin "ERROR" (a stub), and a route that comes
back to a pin it already reached (or to the driver) names that pin again: such a node is kept as a wire node of the net, so its resistance
and capacitance stay in the tree; how many there were is printed.

--cap-scale K multiplies every wire capacitance by K (a what-if for a LEF whose layers
have area capacitance only, no fringe).
"""
import os
import re
import sys
import threading
sys.setrecursionlimit(1000000)


def die(msg):
    sys.stderr.write("rc2spef.py: %s\n" % msg)
    sys.stderr.flush()
    os._exit(1)


def netlist_names(path):
    """Port names (scalars, vector bases) and every identifier of the netlist."""
    scalars, vectors, idents = set(), set(), set()
    with open(path) as f:
        text = f.read()
    for m in re.finditer(r'^\s*(input|output|inout)\s+(\[[^\]]*\]\s*)?([^;]+);', text, re.M):
        for name in m.group(3).split(','):
            (vectors if m.group(2) else scalars).add(name.strip())
    idents.update(re.findall(r'[A-Za-z_][A-Za-z0-9_$]*', text))
    return scalars, vectors, idents


def main():
    # the RC trees of long nets nest thousands deep: parse them in a thread with a big stack
    threading.stack_size(512 * 1024 * 1024)
    t = threading.Thread(target=run)
    t.start()
    t.join()
    sys.exit(status[0])


status = [1]


def run():
    scale = 1.0
    if len(sys.argv) == 6 and sys.argv[1] == '--cap-scale':
        scale = float(sys.argv[2])
        del sys.argv[1:3]
    if len(sys.argv) != 4:
        die("usage: rc2spef.py [--cap-scale K] NETLIST.v ROUTED.rc OUT.spef")
    scalars, vectors, idents = netlist_names(sys.argv[1])

    def netname(n):
        if n in scalars:
            return n
        m = re.match(r'^(.*)\[(\d+)\]$', n)
        if m and m.group(1) in vectors:
            return n
        n2 = re.sub(r'[\[\].$]', '_', n)
        if n2 not in idents:
            die("net %s (netlist name %s) is not in %s" % (n, n2, sys.argv[1]))
        return n2

    def pin(p):
        if p.startswith('PIN/'):
            return ('P', p[4:])
        inst, sep, term = p.rpartition('/')
        if not sep:
            die("malformed pin %r" % p)
        return ('I', inst + ':' + term)

    out = []
    nnets = 0
    stubs = 0
    with open(sys.argv[2]) as f:
        for lineno, line in enumerate(f, 1):
            toks = line.replace('(', ' ( ').replace(')', ' ) ').replace(',', ' , ').split()
            if not toks:
                continue
            pos = 0

            def take():
                nonlocal pos
                if pos >= len(toks):
                    die("%s:%d: line ends early" % (sys.argv[2], lineno))
                t = toks[pos]
                pos += 1
                return t

            net = netname(take())
            ndrv = int(take())
            if ndrv != 1:
                die("%s:%d: net %s has %d drivers" % (sys.argv[2], lineno, net, ndrv))
            drv = take()
            nrcv = int(take())
            caps, ress, rcvs = [], [], []
            seen = set()
            counter = [0]
            nstub = [0]

            def node(parent):
                # after "(": R C [pin] children ")"
                r = float(take())
                c = float(take()) * scale
                t = toks[pos] if pos < len(toks) else None
                me = None
                if t not in ('(', ')', ','):
                    t = take()
                    if t == 'ERROR' or t in seen:
                        nstub[0] += 1
                    else:
                        seen.add(t)
                        kind, name = pin(t)
                        rcvs.append((kind, name))
                        me = name
                if me is None:
                    counter[0] += 1
                    me = "%s:%d" % (net, counter[0])
                caps.append((me, c))
                ress.append((parent, me, max(r, 1e-3)))
                while True:
                    t = take()
                    if t == ',':
                        continue
                    if t == '(':
                        node(me)
                        continue
                    if t == ')':
                        return
                    die("%s:%d: unexpected %r" % (sys.argv[2], lineno, t))

            dkind, dname = pin(drv)
            seen.add(drv)
            while pos < len(toks):
                t = take()
                if t == ',':
                    continue
                if t != '(':
                    die("%s:%d: expected '(' not %r" % (sys.argv[2], lineno, t))
                node(dname)
            stubs += nstub[0]
            if len(rcvs) != nrcv:
                die("%s:%d: net %s: %d receivers, the line says %d" % (sys.argv[2], lineno, net, len(rcvs), nrcv))
            total = sum(c for _, c in caps)
            out.append("*D_NET %s %.6g" % (net, total))
            out.append("*CONN")
            # a port that drives the net is a chip input (I); a receiving port an output (O)
            out.append("*%s %s %s" % (dkind, dname, 'I' if dkind == 'P' else 'O'))
            for kind, name in rcvs:
                out.append("*%s %s %s" % (kind, name, 'O' if kind == 'P' else 'I'))
            out.append("*CAP")
            for i, (n, c) in enumerate(caps, 1):
                out.append("%d %s %.6g" % (i, n, c))
            out.append("*RES")
            for i, (a, b, r) in enumerate(ress, 1):
                out.append("%d %s %s %.6g" % (i, a, b, r))
            out.append("*END")
            out.append("")
            nnets += 1
    if nnets == 0:
        die("%s: no nets" % sys.argv[2])
    head = ['*SPEF "IEEE 1481-1998"', '*DESIGN "sf_comp"', '*DATE "-"', '*VENDOR "semiframe"',
            '*PROGRAM "syn/asic/rc2spef.py from qrouter RC"', '*VERSION "1"', '*DESIGN_FLOW "qflow"',
            '*DIVIDER /', '*DELIMITER :', '*BUS_DELIMITER [ ]',
            '*T_UNIT 1 NS', '*C_UNIT 1 PF', '*R_UNIT 1 OHM', '*L_UNIT 1 HENRY', '']
    with open(sys.argv[3], 'w') as f:
        f.write("\n".join(head + out) + "\n")
    print("rc2spef.py: %d nets, %d stub nodes without a new pin kept as wire" % (nnets, stubs))
    status[0] = 0


main()
