"""The reference pipeline: the tools that turn harness runs into the published reference set.

A floor of its own above the harness (docs/design.md): it imports ``harness`` and
``musclebench``, and nothing in ``harness`` proper imports it. Each tool is a command::

    python -m harness.reference.set          # run, or resume, the reference set (agents.evaluate per run)
    python -m harness.reference.publish      # bring one finished result into the repository
    python -m harness.reference.report       # the tables and figures of kept results
    python -m harness.reference.rerun        # the re-run check of seed 0 of a result
    python -m harness.reference.best_seed    # a video of the best seed's final policy
    python -m harness.reference.breakdown    # what a result's return is made of, term by term
    python -m harness.reference.start_check  # the walks' paired start-state check

``checkout`` is what the set and the re-run check share: the checkout whose code runs, its
commit, and the environment of a child run that imports that code; ``runs`` is the set's table
of runs and the state of its out folder, which ``set`` drives.
"""
