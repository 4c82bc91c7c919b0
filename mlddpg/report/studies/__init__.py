"""The studies' numeric cores: what the table scripts of studies/<name>/ compute from the
numbers they load (paired differences, intervals, means, first reaches, claims), one module per
study; the scripts keep the file reading and the printing."""
