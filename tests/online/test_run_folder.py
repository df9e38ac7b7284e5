import json

import pytest

from biteband_sim.online.errors import RunFolderError
from biteband_sim.online.run_folder import FORMAT_NAME, check_run_folder


def _claim(folder, key, experiment="exp1"):
    """A run folder claimed by this code."""
    from biteband_sim.code_version import code_identity

    folder.mkdir(parents=True, exist_ok=True)
    (folder / "config.json").write_text(json.dumps(
        {"format": FORMAT_NAME, "experiment_key": key, "code": code_identity().to_json_dict(),
         "config": {"experiment": experiment}}))


def test_a_missing_or_empty_folder_is_used(tmp_path):
    check_run_folder(tmp_path / "new" / "run", "k", force=False)
    assert (tmp_path / "new" / "run").is_dir()
    check_run_folder(tmp_path / "new" / "run", "k", force=False)


def test_a_folder_with_a_different_experiment_is_refused_even_with_force(tmp_path):
    _claim(tmp_path / "run", "other", "exp2")
    with pytest.raises(RunFolderError, match="different experiment, exp2"):
        check_run_folder(tmp_path / "run", "mine", force=True)


def test_the_same_experiment_needs_force(tmp_path):
    _claim(tmp_path / "run", "mine")
    with pytest.raises(RunFolderError, match="--force"):
        check_run_folder(tmp_path / "run", "mine", force=False)
    check_run_folder(tmp_path / "run", "mine", force=True)


def test_a_folder_of_unrelated_files_is_refused(tmp_path):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "notes.txt").write_text("x")
    with pytest.raises(RunFolderError, match="not empty"):
        check_run_folder(tmp_path / "run", "k", force=True)


def test_the_same_experiment_may_be_resumed(tmp_path):
    _claim(tmp_path / "run", "mine")
    with pytest.raises(RunFolderError, match="--resume to finish it or --force"):
        check_run_folder(tmp_path / "run", "mine", force=False)
    check_run_folder(tmp_path / "run", "mine", force=False, resume=True)
    _claim(tmp_path / "other", "theirs")
    with pytest.raises(RunFolderError, match="different experiment"):
        check_run_folder(tmp_path / "other", "mine", force=False, resume=True)


def _claim_with_code(folder, key, code, **extra):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "config.json").write_text(json.dumps(
        {"format": FORMAT_NAME, "experiment_key": key, "package_version": "0.0.9",
         "code": code, "config": {"experiment": "exp1"}, **extra}))


def _other_code():
    return {"package_version": "0.0.9", "source_sha256": "ab" * 32, "files": 3}


def test_every_claim_returns_this_codes_identity(tmp_path):
    from biteband_sim.code_version import code_identity

    assert check_run_folder(tmp_path / "new", "k", force=False) == {"code": code_identity().to_json_dict()}


def test_resuming_a_folder_of_the_same_code_is_allowed(tmp_path):
    from biteband_sim.code_version import code_identity

    _claim_with_code(tmp_path / "run", "mine", code_identity().to_json_dict())
    fields = check_run_folder(tmp_path / "run", "mine", force=False, resume=True)
    assert fields == {"code": code_identity().to_json_dict()}


def test_resuming_a_folder_of_other_code_is_refused_in_one_line_naming_both(tmp_path):
    from biteband_sim.code_version import code_identity

    _claim_with_code(tmp_path / "run", "mine", _other_code())
    with pytest.raises(RunFolderError) as info:
        check_run_folder(tmp_path / "run", "mine", force=False, resume=True)
    message = str(info.value)
    assert len(message.splitlines()) == 1
    assert "biteband-sim 0.0.9 (source abababababab)" in message
    assert code_identity().label() in message and "--resume-any-code" in message


def test_resume_any_code_resumes_and_records_the_other_code(tmp_path):
    from biteband_sim.code_version import code_identity

    _claim_with_code(tmp_path / "run", "mine", _other_code())
    fields = check_run_folder(tmp_path / "run", "mine", force=False, resume=True, any_code=True)
    assert fields == {"code": code_identity().to_json_dict(), "resumed_from_code": [_other_code()]}
    # A later resume by this code keeps the record of the mixed-in code.
    _claim_with_code(tmp_path / "run", "mine", fields["code"], resumed_from_code=[_other_code()])
    assert check_run_folder(tmp_path / "run", "mine", force=False, resume=True) == fields


def test_force_reruns_a_folder_of_other_code_without_asking(tmp_path):
    from biteband_sim.code_version import code_identity

    _claim_with_code(tmp_path / "run", "mine", _other_code())
    assert check_run_folder(tmp_path / "run", "mine", force=True) == {"code": code_identity().to_json_dict()}


@pytest.mark.parametrize("code", [None, "abc", {"package_version": "0.0.9"},
                                  {"package_version": "0.0.9", "source_sha256": "x", "files": 1}])
def test_a_folder_without_a_valid_code_identity_predates_code_hashing(tmp_path, code):
    from biteband_sim.code_version import code_identity

    _claim_with_code(tmp_path / "run", "mine", code)
    with pytest.raises(RunFolderError, match="predates code hashing") as info:
        check_run_folder(tmp_path / "run", "mine", force=False, resume=True)
    assert "biteband-sim 0.0.9" in str(info.value) and code_identity().label() in str(info.value)
    assert len(str(info.value).splitlines()) == 1
    fields = check_run_folder(tmp_path / "run", "mine", force=False, resume=True, any_code=True)
    assert fields["resumed_from_code"] == [{"package_version": "0.0.9", "source_sha256": None}]


def test_a_folder_holding_only_temp_files_of_a_killed_write_counts_as_empty(tmp_path):
    from biteband_sim.online.run_folder import check_run_folder, remove_debris

    out = tmp_path / "run"
    out.mkdir()
    (out / ".config.json.x1.tmp").write_text("{")  # killed while claiming the folder
    check_run_folder(out, "k" * 64, force=False)
    assert remove_debris(out) == [out / ".config.json.x1.tmp"] and not any(out.iterdir())


def test_a_resume_with_another_warm_start_mode_or_rounds_is_refused(tmp_path):
    from biteband_sim.online.config import exp2_config
    from biteband_sim.online.experiment import experiment_key

    inputs = {"checkpoint": {"sha256": "c"}, "logged": {"sha256": "l"}, "best_set_table": {"sha256": "b"}}
    bandit = experiment_key(exp2_config("banana"), inputs)
    full = experiment_key(exp2_config("banana", warm_start="full"), inputs)
    longer = experiment_key(exp2_config("banana", pretrain_rounds=20_000), inputs)
    assert len({bandit, full, longer}) == 3
    assert experiment_key(exp2_config("banana"), inputs) == bandit
    _claim(tmp_path / "run", bandit, "exp2")
    for other in (full, longer):
        with pytest.raises(RunFolderError, match="different experiment, exp2"):
            check_run_folder(tmp_path / "run", other, force=False, resume=True)
    check_run_folder(tmp_path / "run", bandit, force=False, resume=True)


def test_run_folders_written_before_the_warm_start_option_keep_their_identity():
    from biteband_sim.online.config import canonical_key, exp1_config, exp2_config
    from biteband_sim.online.experiment import experiment_key

    inputs = {"checkpoint": {"sha256": "c"}, "best_set_table": {"sha256": "b"}}

    def earlier_key(config):  # the key as it was computed before the two fields existed
        cfg = {k: v for k, v in config.to_dict().items()
               if k not in ("checkpoint", "logged", "best_sets", "warm_start", "pretrain_rounds")}
        return canonical_key({"config": cfg, "inputs": {k: v["sha256"] for k, v in inputs.items()}})

    assert experiment_key(exp1_config(), inputs) == earlier_key(exp1_config())
    full = exp2_config("banana", warm_start="full")
    assert experiment_key(full, inputs) == earlier_key(full)
