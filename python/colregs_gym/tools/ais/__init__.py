"""AIS logs to encounters (``colregs-gym ais``): read the layouts users download (:mod:`.layouts`,
:mod:`.read`: DMA, NOAA MarineCadastre, raw NMEA), clean them (:mod:`.clean`), find encounters
(:mod:`.encounters`) and write each as a scenario with ``"track"`` targets (:mod:`.extract`);
:mod:`.sample` makes AIS logs of the project's own ships in those layouts. Needs the ``[ais]`` extra
(pyarrow, pyais). Import the module you need."""
