from biteband_sim.online.seeding import policy_generator, subsample_generator, world_seed


def test_world_seeds_differ_per_food_trial_and_generation_but_not_per_learner():
    s = world_seed(0, 0, "apple")
    assert s == world_seed(0, 0, "apple", 0)
    assert len({s, world_seed(0, 1, "apple"), world_seed(0, 0, "banana"), world_seed(0, 0, "apple", 1),
                world_seed(1, 0, "apple")}) == 5


def test_policy_streams_depend_on_learner_and_trial_only():
    a = policy_generator(0, "linucb", 2).random(3)
    assert (a == policy_generator(0, "linucb", 2).random(3)).all()
    assert (a != policy_generator(0, "greedy", 2).random(3)).all()
    assert (a != policy_generator(0, "linucb", 3).random(3)).all()


def test_subsample_stream_is_fixed_by_the_experiment_seed():
    assert (subsample_generator(5).integers(0, 100, 5) == subsample_generator(5).integers(0, 100, 5)).all()
