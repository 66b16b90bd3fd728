"""The works the article cites, by the keys its text cites them with."""

# the paper, the methods it builds on and is compared with, the baselines' sources, the
# methods of the reading search and the tools
REFERENCES = [
    ("zhu", "W. Zhu and S. E. Levinson. PQ-Learning: An Efficient Robot Learning Method for Intelligent "
            "Behavior Acquisition. Beckman Institute, University of Illinois at Urbana-Champaign, 2001."),
    ("watkins", "C. J. C. H. Watkins. Learning from Delayed Rewards. PhD thesis, University of "
                "Cambridge, 1989."),
    ("watkinsdayan", "C. J. C. H. Watkins and P. Dayan. Q-learning. Machine Learning 8, 279-292, 1992."),
    ("peng", "J. Peng and R. J. Williams. Incremental multi-step Q-learning. Machine Learning 22, 283-290, 1996."),
    ("lin", "L.-J. Lin. Self-improving reactive agents based on reinforcement learning, planning and "
            "teaching. Machine Learning 8, 293-321, 1992."),
    ("gordon", "G. J. Gordon. Stable function approximation in dynamic programming. Proceedings of the "
               "Twelfth International Conference on Machine Learning, 261-268, 1995."),
    ("boyan", "J. A. Boyan and A. W. Moore. Generalization in reinforcement learning: safely approximating "
              "the value function. Advances in Neural Information Processing Systems 7, 369-376, 1995."),
    ("sutton", "R. S. Sutton and A. G. Barto. Reinforcement Learning: An Introduction. MIT Press, "
               "1998; second edition 2018."),
    ("dyna", "R. S. Sutton. Integrated architectures for learning, planning, and reacting based on "
             "approximating dynamic programming. Proceedings of the Seventh International Conference on "
             "Machine Learning, 216-224, 1990."),
    ("moore", "A. W. Moore and C. G. Atkeson. Prioritized sweeping: reinforcement learning with less "
              "data and less time. Machine Learning 13, 103-130, 1993."),
    ("boba", "Y. Liu, A. Kale, T. Althoff and J. Heer. Boba: Authoring and Visualizing Multiverse "
             "Analyses. IEEE Transactions on Visualization and Computer Graphics 27(2), 1753-1763, 2021."),
    ("multiverse", "A. Sarma, A. Kale, M. Moon, N. Taback, F. Chevalier, J. Hullman and M. Kay. "
                   "multiverse: Multiplexing Alternative Data Analyses in R Notebooks. Proceedings of "
                   "the ACM CHI Conference on Human Factors in Computing Systems, 2023."),
    ("speccurve", "U. Simonsohn, J. P. Simmons and L. D. Nelson. Specification curve analysis. Nature "
                  "Human Behaviour 4, 1208-1214, 2020."),
    ("gymnasium", "M. Towers et al. Gymnasium: A Standard Interface for Reinforcement Learning "
                  "Environments. arXiv:2407.17032, 2024."),
    ("snakemake", "F. Mölder et al. Sustainable data analysis with Snakemake. F1000Research 10:33, 2021."),
]
