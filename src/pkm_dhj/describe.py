"""What the loader read and derived: a report of a mechanism (``pkm-dhj describe``)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

# closure gaps at the start listed by ``describe``: above these (smaller ones are the round-off of frames that meet)
GAP_SHOWN = 1e-12  # [m]
TURN_SHOWN = 1e-9  # [rad]

if TYPE_CHECKING:
    from .mechanism import Mechanism


def report(mech: Mechanism) -> dict[str, Any]:
    """The mechanism as plain data: structure, closures (with the convention they came from), actuators, task,
    the loop structure (mobility, idle mobilities), the reference configuration and the default J_pa settings."""
    from .analysis import make_spec
    from .mechanism import require_mechanism

    require_mechanism(mech, "describe")
    from .errors import PkmError

    kin = mech.kinematics
    st = mech.structure
    ref = mech.reference
    out: dict[str, Any] = {
        "name": mech.name,
        "source": mech.source,
        "layout": "floating platform" if mech.floating else "platform in the tree",
        "topology": mech.topology,
        "topology_note": mech.topology_note,
        "platform": {"link": mech.platform_link, "reference_frame": mech.platform.name},
        "task": {"coordinates": list(mech.task), "orientation": mech.orientation, "parasitic": list(mech.parasitic)},
        "actuators": [{"joint": n, "kind": k} for n, k in zip(mech.actuator_names, mech.actuator_kinds)],
        "closures": [
            {
                "name": c.name,
                "type": c.type,
                "frame1": c.frame1.name,
                "frame2": c.frame2.name,
                "declared": c.element,
                "holds": _holds(c),
            }
            for c in mech.closures
        ],
        "joints": len(kin.dof_names),
        "limbs": [
            {
                "name": limb.name,
                "joints": [kin.dof_names[d] for d in limb.dofs],
                "closure": limb.closure.name if limb.closure else None,
                "actuated": kin.dof_names[limb.dofs[limb.actuated]] if limb.actuated is not None else None,
            }
            for limb in mech.limbs
        ],
        "structure": {
            "mobility": st.mobility,
            "idle_mobilities": st.idle,
            "idle_joints": [list(j) for j in st.idle_joints],
            "velocity_unknowns": st.n_rates,
            "constraint_rows": st.n_constraints,
            "feasible_motions": st.n_feasible,
            "reference_singular": st.reference_singular,
            "conditioning": st.conditioning,
        },
        "reference": {
            "residual": float(ref.residual[0]),
            "pose": dict(zip(mech.pose_coordinates, map(float, ref.state.coords[0]))),
            "joints_moved": {n: float(v) for n, v in zip(kin.dof_names, ref.state.theta[0]) if v != 0.0},
        },
        "start": {  # where cold solves start: the reference, or the generic configuration next to a singular one
            "joints": dict(zip(kin.dof_names, map(float, mech.system("inverse").start_state().theta[0]))),
            "from_sample": mech.system("inverse").starts_from_sample(),
        },
        "length_scale": mech.length_scale,
        "assembly": _assembly(mech),
    }
    try:
        spec = make_spec(mech)
        out["jacobian"] = {
            "method": spec.method,
            "rows": list(spec.rows),
            "rows_chosen_by": spec.chosen_by,
            "p": spec.p,
            "beta_deg": [math.degrees(b) for b in spec.beta],
            "beta_from": spec.beta_from,
            "units": spec.units.unit,
            "units_note": spec.units.note,
        }
    except PkmError as exc:
        out["jacobian"] = {"error": str(exc)}
    return out


def _holds(closure) -> str:
    """What a closure's orientation constraint keeps, in words."""
    where = "coincident frames" if closure.placement == "coincident" else "their relative orientation at q = 0"
    kind = closure.rotation_kind
    if kind == "full":
        return "coincident origins and " + where if closure.position_kind == "point" else "its line and " + where
    if kind == "axis":
        return "its axis, as " + ("in coincident frames" if closure.placement == "coincident" else "at q = 0")
    if kind == "normal":
        return "the angle between its two axes"
    return "coincident origins"


def _assembly(mech: Mechanism) -> dict[str, Any]:
    """How the reference configuration was found: closure gaps at the start, joint moves, CAD near-misses."""
    from .near_misses import near_misses

    a = mech.assembly
    out: dict[str, Any] = {"summary": a.summary() if a else "", "misfit": mech.misfit}
    if a is not None:
        out.update(
            start=a.start,
            gaps=[{"closure": g.closure, "distance": g.distance, "turn": g.turn} for g in a.gaps],
            moved=a.moved,
            at_limit=list(a.at_limit),
            residual=a.residual,
            tolerance=a.tolerance,
        )
    misses = near_misses(mech, mech.reference, band=mech.rank_tolerance if mech.misfit > 0 else 1e-6)
    out["near_misses"] = misses.describe() if misses is not None else None
    return out


def text(mech: Mechanism) -> str:
    """:func:`report` as a human-readable page."""
    r = report(mech)
    lines = [f"{r['name']}  ({r['source']})"]
    lines.append(f"  layout        {r['layout']}; {r['joints']} one-DOF joints")
    topo = r["topology"] + (f" ({r['topology_note']})" if r["topology_note"] else "")
    lines.append(f"  topology      {topo}")
    plat = r["platform"]
    lines.append(f"  platform      link '{plat['link']}', O' at frame '{plat['reference_frame']}'")
    task = r["task"]
    lines.append(
        f"  task          {' '.join(task['coordinates'])} (orientation {task['orientation']}; "
        f"parasitic {' '.join(task['parasitic']) or 'none'})"
    )
    lines.append("  actuators     " + ", ".join(f"{a['joint']} ({a['kind']})" for a in r["actuators"]))
    lines.append(f"  closures      {len(r['closures'])}")
    for c in r["closures"]:
        lines.append(
            f"    {c['name']:<14} {c['type']:<12} {c['frame1']} -> {c['frame2']} (holds {c['holds']})   {c['declared']}"
        )
    if r["limbs"]:
        lines.append(f"  limbs         {len(r['limbs'])}")
        for limb in r["limbs"]:
            act = f", actuated {limb['actuated']}" if limb["actuated"] else ", passive"
            lines.append(f"    {limb['name']:<14} {' '.join(limb['joints'])}{act}")
    s = r["structure"]
    lines.append(
        f"  mobility      {s['mobility']}  (feasible motions {s['feasible_motions']}, idle {s['idle_mobilities']}; "
        f"{s['velocity_unknowns']} velocity unknowns, {s['constraint_rows']} constraint rows)"
    )
    for joints in s["idle_joints"]:
        lines.append(f"    idle        {' '.join(joints)}")
    ref = r["reference"]
    where = "singular; mobility judged next to it" if s["reference_singular"] else "regular"
    asm = r["assembly"]
    start = "q = 0" if not asm.get("start") else "the given reference configuration"
    lines.append(
        f"  reference     assembled nearest {start}, {where}; closure residual {ref['residual']:.3g}; "
        f"conditioning {s['conditioning']:.3g}"
    )
    lines.append(f"    assembly    {asm['summary']}")
    for gap in asm.get("gaps", []):
        if gap["distance"] > GAP_SHOWN or gap["turn"] > TURN_SHOWN:  # (not the round-off of closures that meet)
            turn = f", turned {math.degrees(gap['turn']):.4g} deg" if gap["turn"] > 1e-9 else ""
            lines.append(f"      {gap['closure']:<12} {gap['distance']:.3g} m apart at the start{turn}")
    if mech.misfit > 0:
        lines.append(
            f"    CAD         the closures hold to {mech.misfit:.3g} m (tolerance {asm['tolerance']:.3g} m): "
            "accepted as round-off"
        )
    if asm["near_misses"]:
        lines.append(f"    near-misses {asm['near_misses']}")
    shown = [
        f"{k}={v * 1000 + 0.0:.6g} mm" if k in ("x", "y", "z") else f"{k}={np.degrees(v) + 0.0:.6g} deg"
        for k, v in ref["pose"].items()
    ]
    lines.append("    pose        " + "  ".join(shown))
    if s["reference_singular"] and r["start"]["from_sample"]:  # (where cold solves start: the reference mode's)
        start_joints = ", ".join(f"{n}={v:.4g}" for n, v in r["start"]["joints"].items())
        lines.append(f"    start       the generic configuration next to it, where cold solves start: {start_joints}")
    elif s["reference_singular"]:
        lines.append(
            "    start       cold solves start from the reference: the generic configuration next to it is past "
            "a joint limit"
        )
    jac = r["jacobian"]
    if "error" in jac:
        lines.append(f"  J_pa          {jac['error']}")
    else:
        rows = f", rows {' '.join(jac['rows'])} ({jac['rows_chosen_by']})" if jac["method"] == "eq12" else ""
        lines.append(f"  J_pa          {jac['method']}{rows}, p = {jac['p'] * 1000:.6g} mm, units {jac['units']}")
        lines.append("    beta        " + "  ".join(f"{b:.6g}" for b in jac["beta_deg"]) + f" deg ({jac['beta_from']})")
    return "\n".join(lines)


__all__ = ["report", "text"]
