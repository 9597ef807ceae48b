"""What kind of motion each of the prepared datasets' actions is, and so how the evaluation scores
it: the legs' actions (locomotion: the ankles' speed and the steps per second) and the hands'
(waves: the wrists' speed and swings per second; raise-ups: the wrists' speed). This module and
prepare.py are the only ones that name actions; everything else asks by kind. An action of a new
dataset that is listed nowhere here has no kind and is scored on the measures every action gets.
"""
from __future__ import annotations

# kind -> the table's words for it, the limb scored and the rate measured (None: none)
KINDS = {
    "locomotion": {"title": "walks, turns, run", "limb": "ankles", "rate": "steps_per_s"},
    "waves": {"title": "waves", "limb": "wrists", "rate": "swings_per_s"},
    "raise-ups": {"title": "raise-ups", "limb": "wrists", "rate": None},
}

# action name -> (kind, the long-clip table's group)
ACTIONS = {
    "walk": ("locomotion", "walk, run"), "walk-turn-left": ("locomotion", "turns"),
    "walk-turn-right": ("locomotion", "turns"), "run": ("locomotion", "walk, run"),
    "wave-both-hands": ("waves", "waves"), "wave-left-hand": ("waves", "waves"),
    "wave-right-hand": ("waves", "waves"),
    "raise-up-both-hands": ("raise-ups", "raise-ups"), "raise-up-left-hand": ("raise-ups", "raise-ups"),
    "raise-up-right-hand": ("raise-ups", "raise-ups"),
    # bandai18's walks and dash: legs like the walk and the run (its bow, bye, byebye and guide are
    # gestures of no kind listed here, scored on the wrists)
    "dash": ("locomotion", "walk, run"), "walk-back": ("locomotion", "walk, run"),
    "walk-left": ("locomotion", "walk, run"), "walk-right": ("locomotion", "walk, run"),
}

# the diagnostic ladder's probes (umcvae.diagnose): one action of the legs and one of the hands
LADDER_ACTIONS = ("walk", "wave-right-hand")


def kind_of(name: str) -> str | None:
    """The action's kind (a key of KINDS), or None for an action listed nowhere."""
    entry = ACTIONS.get(str(name))
    return entry[0] if entry else None


def of_kind(kind: str, names=None) -> tuple[str, ...]:
    """The actions of `kind`, in the order of `names` (default: every action listed here)."""
    return tuple(str(n) for n in (ACTIONS if names is None else names) if kind_of(n) == kind)


def limb_of(name: str) -> str:
    """The limb the evaluation scores the action by: the ankles for locomotion, else the wrists."""
    kind = kind_of(name)
    return KINDS[kind]["limb"] if kind else "wrists"


def groups(names) -> dict:
    """The long-clip table's columns: the actions of `names` by group, in the order listed here,
    those listed nowhere last as "others"."""
    names = [str(n) for n in names]
    out: dict = {}
    for action, (_, group) in ACTIONS.items():
        if action in names:
            out.setdefault(group, []).append(action)
    rest = [n for n in names if n not in ACTIONS]
    return {**out, **({"others": rest} if rest else {})}
