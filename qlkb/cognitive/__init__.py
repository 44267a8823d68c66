"""The cognitive level: missions and the meta-rules of prolog/cognitive.pl that switch goals and KBs."""
