"""train_utils.run_dir: what a resume counts as a change of the train config."""
from umcvae.train_utils.run_dir import config_changes


def test_a_retired_key_at_its_off_value_is_no_change_and_at_another_it_is():
    defaults = {"lr": 1e-3, "minutes": None}
    current = {"lr": 1e-3, "minutes": 5}
    assert config_changes({"lr": 1e-3, "minutes": 5, "prior_time_offset": 0, "random_clock_phase": False}, current, defaults) == {}
    assert config_changes({"lr": 1e-3, "minutes": 5, "prior_time_offset": 256}, current, defaults) == \
        {"train.prior_time_offset": [256, None]}  # trained with the clocks moved: not the same run
    assert config_changes({"lr": 2e-3}, current, defaults) == {"train.lr": [2e-3, 1e-3], "train.minutes": [None, 5]}
    assert config_changes({"lr": 1e-3, "minutes": 5, "num_threads": 2}, current, defaults) == {}  # operational
