"""The tasks: the interface every learner, the ground truth and the metrics take, the paper's robot, standard tasks of the field, and the ground truth by policy iteration."""
