"""What a command was asked, and every decision its command line leaves open.

The CLI parses its options into a request (None: not given) and hands it to ``build``, which
resolves each default (the params file's, the objective, the paths) and composes the command:
one module per command group: ``build.collect_command`` (`collect`, `export`),
``build.pretrain_command``, ``build.train_command``, ``build.evaluate_command`` (`eval`, `fqe`,
`view`) and ``build.report_command``, each importing only what its command runs (a stage's
code dependencies follow its imports).
``config`` is the only validator: ``configured`` applies the command line's values to a config
section and lets its dataclass check them, and its one-line error names the option that set the
field (``command_params.FLAGS``), not the params key.
"""

from __future__ import annotations

import dataclasses

from mlddpg.build.command_params import FLAGS
from mlddpg.common.errors import ConfigError


def configured(cfg, command: str, **given):
    """``cfg`` with every value given on ``command``'s command line (None: not given), validated
    by its dataclass; an error names the option (``--steps``), not the key (``train.steps``)."""
    given = {k: v for k, v in given.items() if v is not None}
    try:
        return dataclasses.replace(cfg, **given)
    except ConfigError as exc:
        message = str(exc)
        for flag, key in FLAGS.get(command, {}).items():
            if key.split(".", 1)[1] in given:
                message = message.replace(key, flag)
        raise ConfigError(message) from None
