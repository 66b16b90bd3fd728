import numba

from pqrep.stages import learn, script_context

numba.set_num_threads(min(snakemake.threads, numba.config.NUMBA_NUM_THREADS))
with script_context(snakemake):
    learn(snakemake.input.truth, snakemake.output[0], snakemake.params.spec)
