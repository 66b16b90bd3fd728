"""Every claim's record (judge.claims.RECORDS) quotes the paper's sentence it
judges and says why its rule is fair to it.  The paper's sentences are copied
here, whole (the two claim 9 quotes together as one), by the part of the
paper they stand in, its mathematics as plain text (PQ-learning, Q(λ), β)
and its double quote marks as the paper prints them: each quotation of a
record, cut at its "..." elisions, must be found in them word for word, in
the part it names."""
import re

import pytest

from pqrep.judge import claims

PAPER = {
    "abstract": [
        "This method uses a special action value propagation technique, named the spatial propagation and "
        "temporal propagation, to achieve fast learning convergence in large state spaces.",
        "First, this is a general method, which should be applicable to most reinforcement learning tasks.",
        "Second, the learning is guaranteed to converge to the optimum with a much faster converging speed than "
        "the traditional Q and Q(λ)-learning methods.",
    ],
    "section 2.2": [
        "2) Negative value functions of the neighboring states never receive promotions in propagations.",
        "By choosing a proper distance factor β, the promoted Q values are guaranteed not to exceed the respective "
        "optimums.",
        "In addition, since negative value functions are never promoted, the updating introduced by propagations "
        "would be made monotonically toward the optimums for most states, except for the actions with negative Q "
        "values, when the promotions might be completely wrong.",
        "The “replay” process, which is similar to the “experience replay” technique used by Thrun [1] and Lin "
        "[14], does not affect the learning convergence in general.",
        "According to the analysis of the propagation properties, the PQ-learning method guarantees: a) The Q "
        "values of “non-failed” actions will increase monotonically toward the optimums and b) the values of "
        "“failed” actions could be learned and maintained thereafter if the corresponding state-action pair is "
        "explicitly experienced in learning.",
    ],
    "section 3.1": [
        "Learning states were obtained by uniformly partitioning the feature space with a resolution of 5cm and "
        "1°, respectively.",
    ],
    "section 3.2": [
        "The statistics in Figure 4 shows the superior efficiency of the PQ-learning method, where most states "
        "were learned after 100 episodes while only half states were learned with Q(λ)-learning in 1000 episodes.",
        "In 5000 episodes, the value functions had almost (less than 8% in error) converged to the ground truth "
        "while the error of Q(λ)-learning was around 40% and there were still some states not learned yet.",
        "The PQ-learning, as expected, offered a very good approximation to the ground truth.",
        "Although the PQ-learning had to make more predictions (because more states were learned), it still "
        "outperformed the Q(λ)-learning in terms of both accuracies.",
    ],
    "section 3.3": [
        "However, the robot learned only from its own experience, which means that the correctness of the "
        "teacher was not required.",
        "Encouragingly, remarkable accuracies in action prediction and value estimations were achieved with the "
        "PQ-learning in tens of learning episodes.",
    ],
    "section 4": [  # two sentences, one after the other
        "Secondly, this method does not consider uncertainties in state transitions and rewarding. "
        "Consequently, the learning might be noise sensitive since the influence of the noise would also be "
        "recursively propagated to all related states.",
    ],
}
# a record's sentence: one or more quotations, then where they stand, e.g. (section 3.2, figure 7)
SENTENCE = re.compile(r'^".+" \((?P<where>abstract|section [\d.]+)(?:, figure [\w()]+)?\)$')


def in_records_marks(text):
    """The paper's double quote marks as the records write them, within a quotation: single ones."""
    return text.replace("“", "'").replace("”", "'")


def quoted_parts(sentence):
    """Each quotation's words between its "..." elisions."""
    return [part.strip() for quote in re.findall(r'"(.*?)"', sentence) for part in quote.split("...")
            if part.strip()]


@pytest.mark.parametrize("cid", sorted(claims.RECORDS))
def test_each_record_quotes_the_paper_word_for_word_where_it_says(cid):
    sentence = claims.RECORDS[cid].sentence
    match = SENTENCE.match(sentence)
    assert match, sentence
    where = match["where"]
    text = [in_records_marks(s) for s in PAPER[where]]
    parts = quoted_parts(sentence)
    assert parts
    for part in parts:
        assert any(part in s for s in text), f"claim {cid}: not in the paper's {where}: {part!r}"


@pytest.mark.parametrize("cid", sorted(claims.RECORDS))
def test_each_record_says_why_its_rule_is_fair(cid):
    record = claims.RECORDS[cid]
    assert record.fair.strip() and record.rule.strip() and record.words.strip()
    assert record.id == cid


def test_the_quotations_are_checked_against_the_paper_s_words():
    """The check itself: a word changed, a quotation joined across an
    elision, or a sentence quoted from another part of the paper, is not found."""
    sentence = claims.RECORDS[1].sentence
    assert quoted_parts(sentence)[0] in in_records_marks(PAPER["section 3.2"][0])
    for wrong in (sentence.replace("most states", "all states"), sentence.replace("(section 3.2)", "(abstract)")):
        where = SENTENCE.match(wrong)["where"]
        assert not all(any(p in in_records_marks(s) for s in PAPER[where]) for p in quoted_parts(wrong))
    # claim 2's elision: its words after "..." alone are the paper's
    assert quoted_parts(claims.RECORDS[2].sentence) == [
        "while only half states were learned with Q(λ)-learning in 1000 episodes"]
    # claim 18 quotes two sentences of section 2.2
    assert len(quoted_parts(claims.RECORDS[18].sentence)) == 2


def test_every_claim_has_a_record_and_the_claims_beyond_the_paper_say_so():
    assert sorted(claims.RECORDS) == list(range(1, 20))
    beyond = [cid for cid, r in claims.RECORDS.items() if r.words.startswith("Beyond the paper")]
    assert beyond == [7, 8, 10, 11, 12, 13]
    assert all(claims.RECORDS[cid].fair.startswith("not a claim of the paper's") for cid in (7, 8, 10, 11))
