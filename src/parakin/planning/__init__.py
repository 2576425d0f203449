"""Motion planners; importing this package registers the built-in ones (see :mod:`parakin.planning.registry`)."""

from parakin.planning import brrps_cli, endogenous_cli, linapod_cli, orienting_cli  # noqa: E402,F401  (registration)
