"""rule verification_summary: the verification chapter's plain statements, from the datasets."""
import sys

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821

from gwpaper import verification as v

sm = snakemake  # noqa: F821
paragraphs = v.summary_paragraphs(sm.input.comparison, sm.input.modes, sm.input.fryba, sm.input.filters)
v.write_summary(sm.output[0], paragraphs)
print("\n\n".join(paragraphs))
