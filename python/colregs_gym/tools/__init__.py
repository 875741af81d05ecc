"""Tools built on the environment: ``cli`` (the ``colregs-gym`` command), ``benchmark``, ``datasets``
(JSON Lines) with its formats ``parquet`` (``[parquet]``) and ``minari`` (``[minari]``) and the Ray
backend ``ray_backend`` (``[ray]``), ``plots`` (``[plot]``), ``report_html`` (the self-contained HTML
report, its script and style as package data), ``video`` (``[video]``), ``geojson`` (land from
GeoJSON), ``progress`` (the one progress bar) and ``shards`` (how long runs are cut). Import the module
you need; nothing here is imported eagerly."""
