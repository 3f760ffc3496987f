-- djir.lua: Wireshark dissector for the DJI R SDK protocol (DJI RS-series gimbals) on CAN.
--
-- Reads SocketCAN captures (and anything else Wireshark hands to its CAN dissector, such
-- as candump logs): frames on 0x223 (host to gimbal) and 0x222 (gimbal to host) are
-- reassembled per ID into packets, both CRCs are checked, and every command, reply and push
-- is named with its fields. Filter fields start with "djir." (djir.cmd_set, djir.cmd_id,
-- djir.seq, djir.cmd_type, djir.crc16_ok, djir.crc32_ok, djir.cmd, djir.position_control.yaw,
-- djir.attitude.yaw, ...). Install: docs/wireshark.md. The per-message table is
-- djir_messages.lua beside this file, generated from the djir Python package
-- (tools/wireshark/gen_fields.py).
--
-- Not affiliated with DJI.

local script_dir = (debug.getinfo(1, "S").source:match("^@(.*[/\\])") or "./")
local T = dofile(script_dir .. "djir_messages.lua")

local HOST_TX, GIMBAL_TX = 0x223, 0x222
local MIN_LEN, MAX_LEN = 17, 1023

local djir = Proto("djir", "DJI R SDK")

---------------------------------------------------------------------------------------------
-- fields
local RC = {[0] = "success", [1] = "parse_error", [2] = "execution_failed", [255] = "undefined_error"}
for _, f in ipairs(T.status_reply.fields) do
    if f.name == "return_code" then RC = f.values end
end

local F = {
    sof = ProtoField.uint8("djir.sof", "SOF", base.HEX),
    length = ProtoField.uint16("djir.length", "Length", base.DEC, nil, 0x03FF),
    version = ProtoField.uint16("djir.version", "Version", base.DEC, nil, 0xFC00),
    cmd_type = ProtoField.uint8("djir.cmd_type", "CmdType", base.HEX),
    is_reply = ProtoField.bool("djir.is_reply", "Is reply", 8, nil, 0x20),
    reply_mode = ProtoField.uint8("djir.reply_mode", "Reply mode (0 none, 1 optional, 2-31 required)", base.DEC, nil, 0x1F),
    enc = ProtoField.uint8("djir.enc", "ENC", base.HEX),
    res = ProtoField.bytes("djir.res", "RES"),
    seq = ProtoField.uint16("djir.seq", "SEQ", base.DEC_HEX),
    crc16 = ProtoField.uint16("djir.crc16", "CRC16", base.HEX),
    crc16_ok = ProtoField.bool("djir.crc16_ok", "CRC16 good"),
    cmd_set = ProtoField.uint8("djir.cmd_set", "CmdSet", base.HEX),
    cmd_id = ProtoField.uint8("djir.cmd_id", "CmdID", base.HEX),
    cmd = ProtoField.string("djir.cmd", "Command"),
    kind = ProtoField.string("djir.kind", "Kind"),
    layout = ProtoField.string("djir.layout", "Reply layout"),
    payload = ProtoField.bytes("djir.payload", "Payload"),
    return_code = ProtoField.uint8("djir.return_code", "Return code", base.HEX, RC),
    crc32 = ProtoField.uint32("djir.crc32", "CRC32", base.HEX),
    crc32_ok = ProtoField.bool("djir.crc32_ok", "CRC32 good"),
    frames = ProtoField.uint16("djir.frames", "CAN frames"),
    frame = ProtoField.framenum("djir.frame", "Frame"),
    fragment = ProtoField.bytes("djir.fragment", "Packet bytes in this frame"),
    request_in = ProtoField.framenum("djir.request_in", "Command in frame", base.NONE, frametype.REQUEST),
    param_id = ProtoField.uint8("djir.param.id", "Parameter ID", base.HEX),
    param_name = ProtoField.string("djir.param.name", "Parameter"),
    param_len = ProtoField.uint8("djir.param.length", "Length"),
    param_raw = ProtoField.bytes("djir.param.raw", "Value"),
    att_yaw = ProtoField.float("djir.attitude.yaw", "Attitude yaw (deg)"),
    att_roll = ProtoField.float("djir.attitude.roll", "Attitude roll (deg)"),
    att_pitch = ProtoField.float("djir.attitude.pitch", "Attitude pitch (deg)"),
    joint_yaw = ProtoField.float("djir.joint.yaw", "Joint yaw (deg)"),
    joint_roll = ProtoField.float("djir.joint.roll", "Joint roll (deg)"),
    joint_pitch = ProtoField.float("djir.joint.pitch", "Joint pitch (deg)"),
}

local function label(name)
    return (name:gsub("_", " "):gsub("^%l", string.upper))
end

-- One ProtoField per (message, field) of the generated table: djir.<message>.<field>.
local MF = {}
local function field_for(prefix, f)
    local abbr = prefix .. "." .. f.name
    if MF[abbr] then return MF[abbr] end
    local text = label(f.name) .. ((f.unit and f.unit ~= "") and (" (" .. f.unit .. ")") or "")
    local pf
    if f.kind == "tenths" then
        pf = ProtoField.float(abbr, text)
    elseif f.kind == "bool" then
        pf = ProtoField.bool(abbr, text)
    elseif f.kind == "enum" then
        pf = ProtoField.uint16(abbr, text, base.DEC, f.values)
    elseif f.kind == "version" then
        pf = ProtoField.string(abbr, text)
    elseif f.kind == "u8_list" then
        pf = ProtoField.uint8(abbr, text, base.HEX)
    elseif f.signed then
        pf = ProtoField.int32(abbr, text)
    else
        pf = ProtoField.uint32(abbr, text)
    end
    MF[abbr] = pf
    return pf
end

local BY_KEY = {}
local CMD_SETS = {}
for _, s in ipairs(T.cmd_sets) do CMD_SETS[s] = true end
for _, m in ipairs(T.messages) do
    BY_KEY[m.cmd_set * 256 + m.cmd_id] = m
    for _, side in ipairs({"command", "reply"}) do
        for _, v in ipairs(m[side] or {}) do
            for _, f in ipairs(v.fields) do
                if f.kind ~= "tlv_list" then field_for("djir." .. m.name, f) end
            end
        end
    end
end
for _, p in ipairs(T.params) do
    for _, f in ipairs(p.fields) do field_for("djir.param." .. p.name, f) end
end

local all = {}
for _, v in pairs(F) do all[#all + 1] = v end
for _, v in pairs(MF) do all[#all + 1] = v end
djir.fields = all

local E = {
    bad_crc16 = ProtoExpert.new("djir.bad_crc16", "Header CRC16 mismatch", expert.group.CHECKSUM, expert.severity.ERROR),
    bad_crc32 = ProtoExpert.new("djir.bad_crc32", "Packet CRC32 mismatch", expert.group.CHECKSUM, expert.severity.ERROR),
    bad_length = ProtoExpert.new("djir.bad_length", "SOF with an impossible length", expert.group.MALFORMED, expert.severity.ERROR),
    skipped = ProtoExpert.new("djir.skipped", "Bytes outside any packet skipped", expert.group.SEQUENCE, expert.severity.WARN),
    bad_payload = ProtoExpert.new("djir.bad_payload", "Payload does not decode", expert.group.MALFORMED, expert.severity.ERROR),
    unknown_command = ProtoExpert.new("djir.unknown_command", "Unknown CmdSet/CmdID", expert.group.UNDECODED, expert.severity.WARN),
    unpaired_reply = ProtoExpert.new("djir.unpaired_reply", "Legacy-layout reply without its command", expert.group.SEQUENCE, expert.severity.NOTE),
    encrypted = ProtoExpert.new("djir.encrypted", "Encrypted packet (not decoded)", expert.group.UNDECODED, expert.severity.NOTE),
    failed = ProtoExpert.new("djir.failed", "The gimbal refused the command", expert.group.RESPONSE_CODE, expert.severity.NOTE),
}
djir.experts = {E.bad_crc16, E.bad_crc32, E.bad_length, E.skipped, E.bad_payload, E.unknown_command,
    E.unpaired_reply, E.encrypted, E.failed}

---------------------------------------------------------------------------------------------
-- CRCs (reflected tables): CRC16 poly 0x8005 init 0xC55C; CRC32 poly 0x04C11DB7 init 0xC55C0000
local band, bxor, rshift = bit32.band, bit32.bxor, bit32.rshift
local T16, T32 = {}, {}
for i = 0, 255 do
    local a, b = i, i
    for _ = 1, 8 do
        a = (band(a, 1) ~= 0) and bxor(rshift(a, 1), 0xA001) or rshift(a, 1)
        b = (band(b, 1) ~= 0) and bxor(rshift(b, 1), 0xEDB88320) or rshift(b, 1)
    end
    T16[i], T32[i] = a, b
end
local function crc16(s, n)
    local c = 0x3AA3
    for i = 1, n do c = bxor(rshift(c, 8), T16[band(bxor(c, s:byte(i)), 0xFF)]) end
    return c
end
local function crc32(s, n)
    local c = 0x00003AA3
    for i = 1, n do c = bxor(rshift(c, 8), T32[band(bxor(c, s:byte(i)), 0xFF)]) end
    return c
end
local function le(s, i, n)
    local v = 0
    for k = n - 1, 0, -1 do v = v * 256 + s:byte(i + k) end
    return v
end

---------------------------------------------------------------------------------------------
-- Reassembly: first pass only; what each frame completed is kept by frame number.
local streams, results, requests

local function reset()
    streams, results, requests = {}, {}, {}
end
reset()
djir.init = reset

local function record(num, ev)
    local r = results[num]
    if not r then r = {} results[num] = r end
    r[#r + 1] = ev
end

local function drop(st, k)
    st.buf = st.buf:sub(k + 1)
    while k > 0 and #st.segs > 0 do
        local seg = st.segs[1]
        if seg.n <= k then
            k = k - seg.n
            table.remove(st.segs, 1)
        else
            seg.n = seg.n - k
            k = 0
        end
    end
end

local function frames_of(st, n)
    local out, left = {}, n
    for _, seg in ipairs(st.segs) do
        if left <= 0 then break end
        out[#out + 1] = seg.num
        left = left - seg.n
    end
    return out
end

local function feed(can_id, num, data)
    local st = streams[can_id]
    if not st then st = {buf = "", segs = {}} streams[can_id] = st end
    st.buf = st.buf .. data
    st.segs[#st.segs + 1] = {num = num, n = #data}
    while true do
        local pos = st.buf:find("\170", 1, true)
        if pos == nil then
            if #st.buf > 0 then record(num, {kind = "skipped", bytes = #st.buf}) end
            drop(st, #st.buf)
            return
        end
        if pos > 1 then
            record(num, {kind = "skipped", bytes = pos - 1})
            drop(st, pos - 1)
        end
        local b = st.buf
        if #b < 3 then return end
        local len = band(le(b, 2, 2), 0x3FF)
        if len < MIN_LEN or len > MAX_LEN then
            record(num, {kind = "bad_length", bytes = b:sub(1, 3), length = len})
            drop(st, 1)
        elseif #b < 12 then
            return
        elseif crc16(b, 10) ~= le(b, 11, 2) then
            record(num, {kind = "bad_crc16", bytes = b:sub(1, 12), frames = frames_of(st, 12)})
            drop(st, 1)
        elseif #b < len then
            return
        elseif crc32(b, len - 4) ~= le(b, len - 3, 4) then
            record(num, {kind = "bad_crc32", bytes = b:sub(1, len), frames = frames_of(st, len)})
            drop(st, 1)
        else
            local p = b:sub(1, len)
            local ev = {kind = "packet", bytes = p, frames = frames_of(st, len), can_id = can_id}
            local cmd_type, enc, seq = p:byte(4), p:byte(5), le(p, 9, 2)
            local is_reply = band(cmd_type, 0x20) ~= 0
            if enc == 0 and not is_reply and len >= 18 then
                requests[seq] = {p:byte(13), p:byte(14), num}
            elseif is_reply then
                ev.request = requests[seq]
            end
            record(num, ev)
            drop(st, len)
        end
    end
end

---------------------------------------------------------------------------------------------
-- Decoding one payload with the generated table

local function read_field(tvb, off, f)
    local raw = tvb(off + f.off, f.width):le_uint()
    local v = rshift(band(raw, f.mask), f.shift)
    local top = f.mask
    if f.signed then
        local bits = 0
        while top > 0 do bits = bits + 1 top = math.floor(top / 2) end
        bits = bits - f.shift
        if v >= 2 ^ (bits - 1) then v = v - 2 ^ bits end
    end
    return v
end

local function version_text(v)
    local b = {}
    for i = 3, 0, -1 do b[#b + 1] = string.format("%02d", math.floor(v / 256 ^ i) % 256) end
    return table.concat(b, ".")
end

local function add_fields(tree, tvb, off, n, prefix, fields, msg_name, values_out)
    for _, f in ipairs(fields) do
        if f.kind == "u8_list" then
            for i = f.off, n - 1 do tree:add(MF[prefix .. "." .. f.name], tvb(off + i, 1)) end
        elseif f.kind == "tlv_list" then
            local i = f.off
            while i + 2 <= n do
                local id, plen = tvb(off + i, 1):uint(), tvb(off + i + 1, 1):uint()
                if i + 2 + plen > n then
                    return false
                end
                local known
                for _, p in ipairs(T.params) do
                    if p.id == id and p.len == plen then known = p end
                end
                local st = tree:add(djir, tvb(off + i, 2 + plen),
                    string.format("Parameter 0x%02x%s", id, known and (" " .. known.name) or ""))
                st:add(F.param_id, tvb(off + i, 1))
                st:add(F.param_len, tvb(off + i + 1, 1))
                if known then st:add(F.param_name, known.name) end
                if plen > 0 then
                    st:add(F.param_raw, tvb(off + i + 2, plen))
                    if known then add_fields(st, tvb, off + i + 2, plen, "djir.param." .. known.name, known.fields) end
                end
                i = i + 2 + plen
            end
            if i ~= n then return false end
        elseif f.off + (f.width or 0) <= n then
            local pf = MF[prefix .. "." .. f.name]
            local v = read_field(tvb, off, f)
            local range = tvb(off + f.off, f.width)
            if f.kind == "tenths" then
                tree:add(pf, range, v / 10)
            elseif f.kind == "bool" then
                tree:add(pf, range, v ~= 0)
            elseif f.kind == "version" then
                tree:add(pf, range, version_text(v))
            else
                tree:add(pf, range, v)
            end
            if values_out then values_out[f.name] = v end
        elseif not f.optional then
            return false
        end
    end
    return true
end

local function pick_variant(variants, tvb, off, n)
    for _, v in ipairs(variants) do
        local len_ok = (v.len == nil) or (v.len == n)
        local match_ok = (v.match_off == nil) or (v.match_off < n and tvb(off + v.match_off, 1):uint() == v.match)
        if len_ok and match_ok then return v end
    end
    return nil
end

local function add_angles(tree, values, yaw, roll, pitch, prefix)
    if values[prefix .. "yaw"] ~= nil then
        tree:add(yaw, values[prefix .. "yaw"] / 10):set_generated()
        tree:add(roll, values[prefix .. "roll"] / 10):set_generated()
        tree:add(pitch, values[prefix .. "pitch"] / 10):set_generated()
    end
end

local function dissect_body(tree, tvb, off, n, m, is_reply, pinfo)
    local variants = m.command
    if is_reply then variants = m.reply end -- nil for a status reply
    if is_reply and not m.answered then
        tree:add_proto_expert_info(E.bad_payload, m.name .. " is never answered, yet a reply arrived")
        return "bad_payload"
    end
    local v = variants and pick_variant(variants, tvb, off, n)
    local values = {}
    if is_reply and n >= 1 then
        local rc = tvb(off, 1):uint()
        if v == nil and (variants == nil or rc ~= 0) then
            -- a status reply, or a failed reply cut short: only the return code counts
            tree:add(F.return_code, tvb(off, 1))
            if n == 1 or rc ~= 0 then
                if rc ~= 0 then tree:add_proto_expert_info(E.failed, "return code " .. (RC[rc] or rc)) end
                return nil
            end
        end
    end
    if v == nil then
        tree:add_proto_expert_info(E.bad_payload, string.format("%s: %d payload bytes do not decode", m.name, n))
        return "bad_payload"
    end
    if is_reply then tree:add(F.return_code, tvb(off, 1)) end
    local ok = add_fields(tree, tvb, off, n, "djir." .. m.name, v.fields, m.name, values)
    if not ok then
        tree:add_proto_expert_info(E.bad_payload, m.name .. ": payload does not decode")
        return "bad_payload"
    end
    if m.name == "get_angles" and is_reply then
        if values.data_type == 1 then add_angles(tree, values, F.att_yaw, F.att_roll, F.att_pitch, "") end
        if values.data_type == 2 then add_angles(tree, values, F.joint_yaw, F.joint_roll, F.joint_pitch, "") end
    elseif m.name == "parameter_push" then
        add_angles(tree, values, F.att_yaw, F.att_roll, F.att_pitch, "")
        add_angles(tree, values, F.joint_yaw, F.joint_roll, F.joint_pitch, "joint_")
    end
    if is_reply and values.return_code and values.return_code ~= 0 then
        tree:add_proto_expert_info(E.failed, "return code " .. (RC[values.return_code] or values.return_code))
    end
    return nil
end

local function hex(s)
    return (s:gsub(".", function(c) return string.format("%02x", c:byte()) end))
end

local function add_header(tree, tvb, crc16_ok)
    tree:add(F.sof, tvb(0, 1))
    tree:add_le(F.length, tvb(1, 2))
    tree:add_le(F.version, tvb(1, 2))
    local ct = tree:add(F.cmd_type, tvb(3, 1))
    ct:add(F.is_reply, tvb(3, 1))
    ct:add(F.reply_mode, tvb(3, 1))
    tree:add(F.enc, tvb(4, 1))
    tree:add(F.res, tvb(5, 3))
    tree:add_le(F.seq, tvb(8, 2))
    tree:add_le(F.crc16, tvb(10, 2))
    tree:add(F.crc16_ok, crc16_ok):set_generated()
end

local function add_frames(tree, frames)
    if frames and #frames > 0 then
        tree:add(F.frames, #frames):set_generated()
        for _, f in ipairs(frames) do tree:add(F.frame, f):set_generated() end
    end
end

local function show_packet(ev, root, pinfo)
    local p = ev.bytes
    local tvb = ByteArray.new(hex(p)):tvb("DJI R packet")
    local len = #p
    local tree = root:add(djir, tvb(), "DJI R SDK packet")
    add_header(tree, tvb, true)
    add_frames(tree, ev.frames)
    local cmd_type, enc, seq = p:byte(4), p:byte(5), le(p, 9, 2)
    local is_reply = band(cmd_type, 0x20) ~= 0
    local dlen = len - 16
    local info
    if enc ~= 0 then
        tree:add(F.payload, tvb(12, dlen))
        tree:add_proto_expert_info(E.encrypted)
        info = string.format("encrypted packet seq=%d", seq)
    else
        local cs, ci, off, layout
        if is_reply then
            if dlen >= 2 and CMD_SETS[p:byte(13)] then
                layout, cs, ci, off = "latest", p:byte(13), p:byte(14), 14
            else
                layout, off = "legacy", 12
                if ev.request then cs, ci = ev.request[1], ev.request[2] end
            end
        elseif dlen >= 2 then
            cs, ci, off = p:byte(13), p:byte(14), 14
        end
        local kind = is_reply and "reply" or "command"
        if off == 14 then
            tree:add(F.cmd_set, tvb(12, 1))
            tree:add(F.cmd_id, tvb(13, 1))
        elseif cs ~= nil then
            tree:add(F.cmd_set, cs):set_generated()
            tree:add(F.cmd_id, ci):set_generated()
        end
        if layout then tree:add(F.layout, layout) end
        if is_reply and ev.request then tree:add(F.request_in, ev.request[3]) end
        local m = (cs ~= nil) and BY_KEY[cs * 256 + ci] or nil
        if m and m.push and not is_reply then kind = "push" end
        tree:add(F.kind, kind)
        local n = (off and (len - 4 - off)) or dlen
        local name = m and m.name or (cs and string.format("0x%02X/0x%02X", cs, ci) or "?")
        tree:add(F.cmd, name)
        local pl = tree:add(F.payload, tvb(off or 12, n))
        info = string.format("%s %s seq=%d", kind, name, seq)
        if off == nil and not is_reply then
            tree:add_proto_expert_info(E.bad_payload, "command without CmdSet/CmdID")
        elseif cs == nil then
            tree:add_proto_expert_info(E.unpaired_reply)
            info = info .. " (unpaired legacy reply)"
        elseif m == nil then
            tree:add_proto_expert_info(E.unknown_command)
        else
            local err = dissect_body(pl, tvb, off, n, m, is_reply, pinfo)
            if err then info = info .. " [" .. err .. "]" end
        end
        tree:append_text(": " .. info)
    end
    tree:add_le(F.crc32, tvb(len - 4, 4))
    tree:add(F.crc32_ok, true):set_generated()
    return info
end

local function show_bad(ev, root)
    local tvb = ByteArray.new(hex(ev.bytes)):tvb("DJI R bytes")
    local tree = root:add(djir, tvb(), "DJI R SDK: " .. ev.kind:gsub("_", " "))
    if ev.kind == "bad_length" then
        tree:add(F.sof, tvb(0, 1))
        tree:add_le(F.length, tvb(1, 2))
        tree:add_proto_expert_info(E.bad_length, string.format("length %d is outside %d..%d", ev.length, MIN_LEN, MAX_LEN))
        return "bad length"
    end
    add_header(tree, tvb, ev.kind ~= "bad_crc16")
    add_frames(tree, ev.frames)
    if ev.kind == "bad_crc16" then
        tree:add_proto_expert_info(E.bad_crc16)
        return "bad CRC16"
    end
    tree:add_le(F.crc32, tvb(#ev.bytes - 4, 4))
    tree:add(F.crc32_ok, false):set_generated()
    tree:add_proto_expert_info(E.bad_crc32)
    return "bad CRC32"
end

function djir.dissector(tvb, pinfo, root)
    local can_id = (pinfo.match_uint or 0)
    if not pinfo.visited then feed(can_id, pinfo.number, tvb:raw()) end
    pinfo.cols.protocol = "DJI R"
    local frame_tree = root:add(djir, tvb(), "DJI R SDK frame")
    frame_tree:add(F.fragment, tvb())
    local infos = {}
    for _, ev in ipairs(results[pinfo.number] or {}) do
        if ev.kind == "packet" then
            infos[#infos + 1] = show_packet(ev, root, pinfo)
        elseif ev.kind == "skipped" then
            frame_tree:add_proto_expert_info(E.skipped, string.format("%d bytes skipped while looking for SOF", ev.bytes))
        else
            infos[#infos + 1] = show_bad(ev, root)
        end
    end
    if #infos == 0 then
        pinfo.cols.info = (can_id == HOST_TX and "host→gimbal" or "gimbal→host") .. " fragment"
    else
        pinfo.cols.info = table.concat(infos, "; ")
    end
    return tvb:len()
end

local can_id_table = DissectorTable.get("can.id")
can_id_table:add(HOST_TX, djir)
can_id_table:add(GIMBAL_TX, djir)
