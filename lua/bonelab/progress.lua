-- progress: the progress of a long step (aligning, measuring, lattices, fits, evaluations) on stderr, the
-- one helper that every such step uses: "LABEL  DONE of TOTAL UNIT  elapsed M:SS  remaining M:SS". On a
-- terminal one line is updated in place (at most 5 times a second) and ended by a newline when the step is
-- done; otherwise a plain line is written every 5 seconds and one when the step is done.
--   local p = progress.new("aligning", #ds, {unit = "samples", quiet = opts.quiet})
--   for i = 1, #ds do ...; p:update(i) end
--   p:finish()
local core = require "bonelab.experiment_core"

local progress = {}

local Progress = {}
Progress.__index = Progress

-- progress.clock(s) -> "M:SS" or "H:MM:SS" (seconds, rounded)
function progress.clock(s)
  s = math.floor(s + 0.5)
  if s >= 3600 then return string.format("%d:%02d:%02d", s // 3600, s // 60 % 60, s % 60) end
  return string.format("%d:%02d", s // 60, s % 60)
end

-- progress.new(label, total [, {unit = "cells", quiet = false, out = io.stderr}]) -> p
function progress.new(label, total, opts)
  opts = opts or {}
  local out = opts.out or io.stderr
  return setmetatable({label = label, total = total, unit = opts.unit or "cells", quiet = opts.quiet,
                       out = out, tty = core.isatty(out), start = core.now(), last = -math.huge, done = 0,
                       open = false}, Progress)
end

-- The line of done of total.
function Progress.line(p, done, now)
  local elapsed = (now or core.now()) - p.start
  local remaining = done > 0 and elapsed / done * (p.total - done) or nil
  return string.format("%-9s %4d of %d %s  elapsed %s  remaining %s", p.label, done, p.total, p.unit,
                       progress.clock(elapsed), remaining and progress.clock(remaining) or "?")
end

local function write(p, done, final)
  local now = core.now()
  if not final and now - p.last < (p.tty and 0.2 or 5) then return end
  -- a plain line that would repeat the last one (the step ended just after it) is left out
  if final and not p.tty and p.shown == done then return end
  p.last, p.shown = now, done
  if p.tty then
    p.out:write("\r", p:line(done, now), "\027[K")
    p.open = not final
    if final then p.out:write("\n") end
  else
    p.out:write(p:line(done, now), "\n")
  end
  p.out:flush()
end

-- p:update(done): done of total so far; the line when it is time for one
function Progress.update(p, done)
  p.done = done
  if not p.quiet then write(p, done, false) end
end

-- p:finish([done]): the step is over (done defaults to the last update's): its last line
function Progress.finish(p, done)
  if p.finished then return end
  p.finished = true
  if not p.quiet then write(p, done or p.done, true) end
end

-- p:abandon(): the step stopped (an error, Ctrl-C): ends the line being updated, so the message that
-- follows starts on a line of its own
function Progress.abandon(p)
  if p.finished then return end
  p.finished = true
  if p.open then
    p.out:write("\n")
    p.out:flush()
    p.open = false
  end
end

-- Ctrl-C's error ("interrupted!", raised by the program's SIGINT hook) turned into the message of the step
-- it stopped. An interruption is an error object whose __tostring is its message, so the program prints it
-- as it is, without a traceback: Ctrl-C is the user's doing, not a failure to locate.
local Interruption = {__name = "bonelab.interruption"}
Interruption.__index = Interruption
Interruption.__tostring = function(e) return e.message end

-- progress.interruption(message) -> an interruption error object
function progress.interruption(message) return setmetatable({message = message}, Interruption) end

-- progress.interrupted(err) -> whether err is Ctrl-C's error or an interruption
function progress.interrupted(err)
  return getmetatable(err) == Interruption or (type(err) == "string" and err:find("interrupted!", 1, true) ~= nil)
end

-- p:stopped(err [, done]) -> the error to raise for err, which stopped the step after done (default: the last
-- update's) of its total: for Ctrl-C "interrupted: LABEL: DONE of TOTAL UNIT done and kept; run again to
-- resume" (an interruption), any other error as it is. Ends the line being updated.
function Progress.stopped(p, err, done)
  p:abandon()
  if getmetatable(err) == Interruption or not progress.interrupted(err) then return err end
  return progress.interruption(string.format("interrupted: %s: %d of %d %s done and kept; run again to resume",
                                             p.label, done or p.done, p.total, p.unit))
end

return progress
