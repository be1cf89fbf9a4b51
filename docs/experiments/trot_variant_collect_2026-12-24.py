"""tawbc-collect (or tawbc-distill, tawbc-eval) with pi_l's (and pi_s's) trot parameters overridden, for screening
teacher variants (docs/RESULTS.md, twenty-ninth and fortieth sessions): the overrides replace TrotParams' defaults of
every expert built in this process and its forked workers. Spawned workers do not see them: run tawbc-distill's
DAgger rollouts with --workers 1 (in this process). For pi_l alone, tawbc-collect, tawbc-distill and tawbc-eval
--loco-trot JSON carry the settings into every worker and record them.

Usage: .venv/bin/python docs/experiments/trot_variant_collect_2026-12-24.py 'FIELD=VALUE[,FIELD=VALUE]' [distill|eval] ARGS...
e.g.  ... 'shin_slope=0,edge_margin=0.04' --expert loco --terrain stairs_up,stairs_down --levels 2-9 \
          --episodes 160 --seed 978 --out runs/s31/coll_x
      ... 'slip_speed=0.1' distill --dataset runs/x/coll --out runs/x/student --workers 1
"""

import dataclasses
import inspect
import sys

from distill import cli as distill_cli
from tawbc_data import collect, evaluate
from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.trot import TrotParams

overrides = {}
for item in filter(None, sys.argv[1].split(",")):
    name, value = item.split("=")
    kind = type(getattr(TrotParams(), name))
    overrides[name] = (value.lower() in ("1", "true")) if kind is bool else kind(value)
params = dataclasses.replace(TrotParams(), **overrides)
# the constructor's defaults in order, with params replaced (pi_s's constructor passes it through)
names = [n for n, p in inspect.signature(LocoExpert.__init__).parameters.items() if p.default is not p.empty]
defaults = list(LocoExpert.__init__.__defaults__)
defaults[names.index("params")] = params
LocoExpert.__init__.__defaults__ = tuple(defaults)
print(f"trot overrides: {overrides}", flush=True)
tools = {"distill": distill_cli.main, "eval": evaluate.main}
tool, rest = (tools[sys.argv[2]], sys.argv[3:]) if sys.argv[2:3] and sys.argv[2] in tools else (collect.main, sys.argv[2:])
sys.exit(tool(rest))
