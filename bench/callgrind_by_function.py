#!/usr/bin/env python3
"""Instructions and calls per collision, by function, from callgrind profiles.

The cost of an interval of a run is the sum of the profiles given with --plus minus the sum of those given
with --minus: either the parts a run dumped during the interval (--plus only), or a long run less a short one
(--plus LONG --minus SHORT), which removes the start-up both share. Costs are exclusive (a function's own
instructions, with whatever the compiler inlined into it); calls are counted at the call sites, so a function
inlined everywhere shows no calls.

  callgrind_by_function.py --collisions N --plus FILE... [--minus FILE...] [--groups edmd|ricochet] [--calls NAME...]
"""
import argparse
import collections
import re
import sys


def read_profile(path):
    """Exclusive Ir per function and calls per callee in one callgrind output file."""
    own = collections.Counter()
    calls = collections.Counter()
    names = {}

    def name(token):
        m = re.match(r'\((\d+)\)(?:\s+(.*))?$', token)
        if not m:
            return token
        if m.group(2):
            names[m.group(1)] = m.group(2)
        return names.get(m.group(1), '?')

    function = None
    callee = None
    skip_cost_line = False
    for raw in open(path, errors='replace'):
        line = raw.rstrip('\n')
        if not line:
            continue
        if line[0].isdigit() or line[0] in '+-*':
            fields = line.split()
            if skip_cost_line:  # the inclusive cost of a call: not this function's own
                skip_cost_line = False
                continue
            if len(fields) > 1 and function is not None:
                own[function] += int(fields[1])
        elif line.startswith('fn='):
            function = name(line[3:])
        elif line.startswith('cfn='):
            callee = name(line[4:])
        elif line.startswith('calls='):
            calls[callee] += int(line[6:].split()[0])
            skip_cost_line = True
        elif line.startswith(('fl=', 'fi=', 'fe=', 'cfi=', 'cfl=', 'ob=', 'cob=')):
            pass  # file and object names share their own compression tables; function names do not need them
    return own, calls


def demangled_base(fn):
    """`ns::Class::method(args) const` -> `Class::method`; C names stay as they are."""
    fn = re.sub(r'\(.*$', '', fn.replace('(anonymous namespace)::', ''))
    fn = re.sub(r'<[^<>]*>', '', re.sub(r'<[^<>]*>', '', fn))
    parts = fn.split('::')
    return '::'.join(parts[-2:]) if len(parts) > 1 else fn


# Parts of the event loop, matched in order; a function matching none is "the rest". Alike in both codes:
# the pair tests of a prediction, its neighbourhood event (leaving the list's sphere, or a cell crossing),
# finding the candidates and scheduling the result, list or cell rebuilds (with the partners' lists), the
# look-ahead (Ricochet's prefetches; EDMD has none), the queue, and the collision itself.
EDMD_GROUPS = [
    ('predictions: pair tests', r'^(findcollisions|findcollision)$'),
    ('predictions: neighbourhood event', r'^findneighborlistupdate$'),
    ('list rebuilds', r'^(makeneighborlist|celloffset|addtocelllist|removefromcelllist)'),
    ('queue', r'^(createevent|addevent|addeventtotree|removeevent|addnexteventlist|step)'),
    ('collisions', r'^(collision|update)$'),
    ('thermostat', r'^(thermostat|random_gaussian|genrand|init_genrand)'),
]
RICOCHET_GROUPS = [
    ('predictions: pair tests', r'^(HardSphere::predict|hard_sphere::predict)'),
    ('predictions: neighbourhood event', r'::nextEvent$|^NeighbourList::earlierAtTheBoundary$'),
    ('predictions: candidates, scheduling', r'::gather$|^Scheduler::predict$'),
    ('look-ahead', r'prefetch|[Dd]rain|visitAhead'),
    ('list rebuilds',
     r'^(NeighbourList|PairLists|CellList|ShearedNeighbourList|CellGrid|StencilRows|neighbour_list|pair_lists)::'),
    ('queue', r'^EventQueue::|^Scheduler::run$'),
    ('collisions', r'collide|executeParticleEvent|streamTo'),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--plus', nargs='+', required=True)
    ap.add_argument('--minus', nargs='*', default=[])
    ap.add_argument('--collisions', type=float, required=True, help='collisions in the interval')
    ap.add_argument('--groups', choices=['edmd', 'ricochet'])
    ap.add_argument('--calls', nargs='*', default=[], help='functions whose calls per collision to print')
    ap.add_argument('--min', type=float, default=5.0, help='list functions from this many instructions per collision')
    a = ap.parse_args()
    own, calls = collections.Counter(), collections.Counter()
    for sign, files in ((1, a.plus), (-1, a.minus)):
        for f in files:
            o, c = read_profile(f)
            for k, v in o.items():
                own[k] += sign * v
            for k, v in c.items():
                calls[k] += sign * v
    n = a.collisions
    total = sum(own.values())
    print(f'instructions per collision: {total / n:.0f} ({n:.0f} collisions)')
    print('by function (own instructions per collision):')
    for k, v in sorted(own.items(), key=lambda kv: -kv[1]):
        if v / n >= a.min:
            print(f'  {v / n:8.1f}  {demangled_base(k)}')
    if a.groups:
        groups = EDMD_GROUPS if a.groups == 'edmd' else RICOCHET_GROUPS
        sums = collections.Counter()
        for k, v in own.items():
            base = demangled_base(k)
            label = next((g for g, pattern in groups if re.search(pattern, base)), 'the rest')
            sums[label] += v
        print('by part:')
        for g, _ in groups + [('the rest', '')]:
            print(f'  {sums[g] / n:8.1f}  {g}')
    for want in a.calls:
        hit = sum(v for k, v in calls.items() if demangled_base(k) == want or k == want)
        print(f'calls of {want} per collision: {hit / n:.3f}')


if __name__ == '__main__':
    sys.exit(main())
