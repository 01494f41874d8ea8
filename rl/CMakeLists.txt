# rl/ — the learner (added with issue 3)
