"""``slump schema``: print the JSON Schema that every command's ``--json`` output follows (a
package resource, :func:`slump.series.app.output.schema`)."""

import json

NAME = "schema"
HELP = "print the JSON Schema of the commands' --json output"


def add_arguments(parser):
    pass


def run(args):
    from slump.series.app.output import schema

    print(json.dumps(schema(), indent=1, ensure_ascii=False))
    return 0
