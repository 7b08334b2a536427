-- The ground store: one SQLite file per part, in WAL mode, in a store directory
-- (part-000001.sqlite, part-000002.sqlite, ...; a new part when the recorder rolls by size or
-- time). Written by ground_recorder (C++) and pixelrig_ground.store (Python import); read by
-- both. A record is acknowledged once the transaction holding it has committed: from then on
-- a crash or kill -9 of the writer cannot lose it (WAL; synchronous=FULL also survives a
-- power cut). Times are integers in ns since 1970 (CLOCK_REALTIME).
--
-- Versions (PRAGMA user_version): 1 the first; 2 adds session.ingest_dropped; 3 adds
-- link_position and gap (a recorder started again after a crash). Readers read
-- every version up to their own and refuse a newer part, naming the file; writers resume
-- only a part of their own version (an older part is left as it is and a new part started).
PRAGMA application_id = 1347965511;   -- 0x50584747 "PXGG": a pixelrig ground store part
PRAGMA user_version = 3;               -- this schema

CREATE TABLE IF NOT EXISTS meta (
  key TEXT PRIMARY KEY,                -- format, schema, part, created_ns, dbc (text of msgs/pixelrig.dbc)
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS source (    -- where frames came from: a CAN interface ("vcan0"),
  id INTEGER PRIMARY KEY,              -- a DDS topic ("dds:downlink", "dds:uplink"),
  name TEXT NOT NULL UNIQUE            -- or a log channel on import ("can0", "vcan1")
);
CREATE TABLE IF NOT EXISTS session (   -- one per start of a writer on this part (resume = new row)
  id INTEGER PRIMARY KEY,
  started_ns INTEGER NOT NULL,
  writer TEXT NOT NULL,                -- "ground_recorder 0.1.0 --can vcan0 ...", "import pass.asc"
  first_frame INTEGER NOT NULL,        -- frame.id of its first frame (may be beyond the last one)
  ingest_dropped INTEGER NOT NULL DEFAULT 0  -- frames the writer had to drop (its ingest queue full)
                                       -- during this session, up to its last commit: updated in
                                       -- the transaction that stores the frames, so after a kill -9
                                       -- it still says how many were lost before that commit
);
CREATE TABLE IF NOT EXISTS frame (
  id INTEGER PRIMARY KEY,              -- order of storing, from 1, never reused
  t_ns INTEGER NOT NULL,               -- [ns] receive time (kernel time for CAN, reception for DDS)
  source INTEGER NOT NULL REFERENCES source(id),
  can_id INTEGER NOT NULL,             -- 11- or 29-bit identifier; error class for error frames
  flags INTEGER NOT NULL,              -- 1 extended, 2 remote, 4 error frame, 8 CAN FD, 16 bit-rate
                                       -- switch, 32 error state indicator, 64 transmitted (not
                                       -- received), 128 replayed (DDS FLAG_REPLAYED)
  dlc INTEGER NOT NULL,                -- data length code as the frame had it (remote: requested)
  data BLOB NOT NULL,                  -- payload exactly as received (0..64 bytes)
  limit_level INTEGER NOT NULL,        -- -1 not decodable, 0 within limits, 1 yellow, 2 red
  origin_ns INTEGER                    -- [ns] time at the origin (DDS: bus time at the ground link)
);
CREATE INDEX IF NOT EXISTS frame_time ON frame (t_ns);
CREATE TABLE IF NOT EXISTS limit_violation (   -- each signal out of its yellow/red range
  frame INTEGER NOT NULL,              -- frame.id
  signal TEXT NOT NULL,                -- "HkPropulsion.fuel_pct"
  value REAL NOT NULL,                 -- physical value, in the signal's unit
  level INTEGER NOT NULL               -- 1 yellow, 2 red
);
CREATE TABLE IF NOT EXISTS link_position (   -- v3: how far each DDS writer's frames are stored
  source INTEGER NOT NULL REFERENCES source(id),
  writer TEXT NOT NULL,                -- the writer's DDS GUID (32 hex digits)
  sequence INTEGER NOT NULL,           -- LinkFrame.link_sequence of its last frame stored
  t_ns INTEGER NOT NULL,               -- [ns] that frame's receive time
  PRIMARY KEY (source, writer)
);                                     -- updated in the transaction of the frames: a recorder
                                       -- resumed after kill -9 skips what it holds already when
                                       -- the writer sends its history again (ground/README.md)
CREATE TABLE IF NOT EXISTS gap (       -- v3: a stretch of time when a source's frames were not
  id INTEGER PRIMARY KEY,              -- all stored (the recorder was down, a writer skipped)
  source INTEGER NOT NULL REFERENCES source(id),
  start_ns INTEGER NOT NULL,           -- [ns] receive time of the last frame stored before; 0: none
  end_ns INTEGER NOT NULL,             -- [ns] receive time of the first frame stored after
  missed INTEGER,                      -- frames known to be missing (link sequence); NULL: unknown
  why TEXT NOT NULL
);
