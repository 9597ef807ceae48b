"""umcvae.data.action_kinds: each action's kind, the limb it is scored by and its table group."""
from umcvae.data.action_kinds import ACTIONS, KINDS, LADDER_ACTIONS, groups, kind_of, limb_of, of_kind
from umcvae.data.prepare import BANDAI10_ACTIONS, BANDAI18_EXTRA


def test_every_action_of_the_shipped_dataset_has_a_kind():
    assert set(BANDAI10_ACTIONS) <= set(ACTIONS) <= set(BANDAI10_ACTIONS + BANDAI18_EXTRA)
    assert {kind_of(a) for a in BANDAI10_ACTIONS} == set(KINDS)
    # bandai18's walks and dash are scored on their legs, its gestures on the wrists
    assert [a for a in BANDAI18_EXTRA if kind_of(a) == "locomotion"] == ["dash", "walk-back", "walk-left", "walk-right"]
    assert set(LADDER_ACTIONS) <= set(ACTIONS)


def test_kinds_limbs_and_groups():
    assert of_kind("locomotion", ["wave-left-hand", "run", "walk"]) == ("run", "walk")
    assert limb_of("walk-turn-left") == "ankles" and limb_of("raise-up-left-hand") == "wrists"
    assert kind_of("bow") is None and limb_of("bow") == "wrists"
    assert groups(["run", "bow", "walk", "wave-both-hands"]) == {"walk, run": ["walk", "run"], "waves": ["wave-both-hands"],
                                                                  "others": ["bow"]}
