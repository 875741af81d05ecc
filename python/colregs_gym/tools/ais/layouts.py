"""The AIS layouts users download, defined once: their columns, their time formats and the words they
use for AIS codes. Read by :mod:`.read` and written by :mod:`.sample`.

* **DMA** (the Danish Maritime Authority's daily ``aisdk-YYYY-MM-DD.csv``): 26 columns, the first
  header field prefixed ``# ``; times ``dd/mm/YYYY HH:MM:SS`` (UTC); navigational status and ship type
  as English words; SOG [kn], COG and heading [deg] decoded, an unavailable value empty (raw
  ``102.3`` / ``360`` / ``511`` also occur in the wild and are cleaned the same way).
* **NOAA** (MarineCadastre.gov's ``AIS_YYYY_MM_DD.csv``): 17 columns, times ``YYYY-MM-DDTHH:MM:SS``
  (UTC); ``VesselType`` and ``Status`` as AIS codes; ``Heading`` 511 when unavailable.
* **NMEA** (raw ``!AIVDM`` sentences, one a line, each with an NMEA 4.0 tag block ``\\c:UNIX*hh\\``
  giving the receiver's time), decoded by ``pyais``: messages 1-3 (Class A position), 18 (Class B
  position), 5 (Class A static) and 24 (Class B static).

The column lists are the archives' own (checked against published readers of both archives).
"""

from __future__ import annotations

__all__ = ["DMA_COLUMNS", "NOAA_COLUMNS", "DMA_TIME", "NOAA_TIME", "NAV_STATUS", "NAV_STATUS_CODE",
           "ship_type_word", "ship_type_code", "LAYOUTS", "detect"]

#: The DMA header's columns, in order (the first written ``# Timestamp``).
DMA_COLUMNS = (
    "Timestamp", "Type of mobile", "MMSI", "Latitude", "Longitude", "Navigational status", "ROT", "SOG",
    "COG", "Heading", "IMO", "Callsign", "Name", "Ship type", "Cargo type", "Width", "Length",
    "Type of position fixing device", "Draught", "Destination", "ETA", "Data source type", "A", "B", "C", "D",
)

#: NOAA MarineCadastre's columns, in order.
NOAA_COLUMNS = (
    "MMSI", "BaseDateTime", "LAT", "LON", "SOG", "COG", "Heading", "VesselName", "IMO", "CallSign",
    "VesselType", "Status", "Length", "Width", "Draft", "Cargo", "TransceiverClass",
)

DMA_TIME = "%d/%m/%Y %H:%M:%S"
NOAA_TIME = "%Y-%m-%dT%H:%M:%S"

#: AIS navigational status codes (ITU-R M.1371-5, messages 1-3) and the DMA's words for them.
NAV_STATUS = {
    0: "Under way using engine", 1: "At anchor", 2: "Not under command", 3: "Restricted maneuverability",
    4: "Constrained by her draught", 5: "Moored", 6: "Aground", 7: "Engaged in fishing",
    8: "Under way sailing", 14: "AIS-SART", 15: "Unknown value",
}
NAV_STATUS_CODE = {v: k for k, v in NAV_STATUS.items()}

#: AIS ship-type codes (ITU-R M.1371-5 Table 53) by the DMA's words: a code range for each word.
_SHIP_TYPES = (
    ("Fishing", 30, 30), ("Towing", 31, 32), ("Dredging", 33, 33), ("Diving", 34, 34), ("Military", 35, 35),
    ("Sailing", 36, 36), ("Pleasure", 37, 37), ("HSC", 40, 49), ("Pilot", 50, 50), ("SAR", 51, 51),
    ("Tug", 52, 52), ("Port tender", 53, 53), ("Anti-pollution", 54, 54), ("Law enforcement", 55, 55),
    ("Medical", 58, 58), ("Passenger", 60, 69), ("Cargo", 70, 79), ("Tanker", 80, 89), ("Other", 90, 99),
)


def ship_type_word(code: int | None) -> str:
    """The DMA's word for an AIS ship-type code (``Undefined`` for 0, none or an unknown code)."""
    for word, lo, hi in _SHIP_TYPES:
        if code is not None and lo <= code <= hi:
            return word
    return "Undefined"


def ship_type_code(word: str) -> int | None:
    """The first AIS ship-type code of a DMA word (``Cargo`` -> 70), None when it names none."""
    for w, lo, _ in _SHIP_TYPES:
        if w.lower() == word.strip().lower():
            return lo
    return None


#: The layouts :func:`detect` knows.
LAYOUTS = ("dma", "noaa", "nmea")


def detect(first_line: str) -> str | None:
    """The layout of a file from its first line: ``dma`` (``# Timestamp,Type of mobile,...``), ``noaa``
    (``MMSI,BaseDateTime,...``), ``nmea`` (a ``!AIVDM`` sentence, bare or after a tag block), or None."""
    line = first_line.lstrip("\ufeff").strip()
    fields = [f.strip() for f in line.lstrip("#").split(",")]
    if fields[:3] == list(DMA_COLUMNS[:3]):
        return "dma"
    if fields[:2] == list(NOAA_COLUMNS[:2]):
        return "noaa"
    body = line.rsplit("\\", 1)[-1] if line.startswith("\\") else line
    if body.startswith(("!AIVDM", "!AIVDO", "!BSVDM", "!ABVDM")):
        return "nmea"
    return None
