"""The workflow's layer: the validated config, the plan (variants, runs, paths, each rule's inputs), code versions, and the stages the rules call."""
