package robozoo;

import java.io.BufferedReader;
import java.io.InputStreamReader;
import java.io.OutputStream;
import java.lang.reflect.Field;
import java.lang.reflect.Method;
import java.net.InetSocketAddress;
import java.net.Socket;
import java.nio.charset.StandardCharsets;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.List;
import java.util.Map;

import robocode.*;
import robocode.robotinterfaces.peer.IAdvancedRobotPeer;
import robocode.robotinterfaces.peer.IBasicRobotPeer;
import robocode.robotinterfaces.peer.IStandardRobotPeer;

/**
 * The engine side of the robozoo bot protocol (bots/protocol.py), spoken from inside Robocode.
 *
 * One TCP connection to the robozoo decision server (127.0.0.1, port from the system property
 * robozoo.bridge.port) lasts the whole battle (static: Robocode keeps a robot's statics from round
 * to round). Each turn the robot sends {"type":"tick","status":...,"events":[...]} and applies the
 * INTENT that comes back; "round" at a round's start, "death" and "round_end" need no answer.
 * Every message carries the bridge's own measurements: "rtt_ns" (the previous exchange's round trip
 * as the robot saw it) and "skipped" (turns this round that the robot never saw: gaps in getTime()).
 */
final class Link {
    private static Socket socket;
    private static BufferedReader in;
    private static OutputStream out;

    private final Robot robot;
    private final boolean advanced;
    private IBasicRobotPeer peer;
    private final List<String> events = new ArrayList<String>();
    private long rttNs = 0;
    private long lastTime = -1;
    private int skipped = 0;
    private Method moveImpl, turnBodyImpl, turnGunImpl, turnRadarImpl, maxVelocity, maxTurnRate;
    private Field commandsField;
    private boolean answered, answeredScan;
    private double pendingFire;

    Link(Robot robot, boolean advanced) {
        this.robot = robot;
        this.advanced = advanced;
    }

    // -- connection ------------------------------------------------------------------------------
    private static synchronized void connect() throws Exception {
        if (socket != null) return;
        int port = Integer.parseInt(System.getProperty("robozoo.bridge.port", System.getenv().getOrDefault("ROBOZOO_BRIDGE_PORT", "0")));
        Socket s = new Socket();
        s.setTcpNoDelay(true);
        s.connect(new InetSocketAddress("127.0.0.1", port), 10000);
        in = new BufferedReader(new InputStreamReader(s.getInputStream(), StandardCharsets.UTF_8), 1 << 16);
        out = s.getOutputStream();
        socket = s;
        String hello = in.readLine();          // the bot speaks first
        if (hello == null || !hello.contains("\"hello\"")) throw new IllegalStateException("no hello: " + hello);
    }

    private void send(String line) throws Exception {
        out.write((line + "\n").getBytes(StandardCharsets.UTF_8));
        out.flush();
    }

    private Map<String, Object> exchange(String line) throws Exception {
        long t0 = System.nanoTime();
        send(line);
        String reply = in.readLine();
        rttNs = System.nanoTime() - t0;
        if (reply == null) throw new IllegalStateException("the decision server closed the connection");
        return Json.parseObject(reply);
    }

    // -- the turn loop -----------------------------------------------------------------------------
    void run() {
        try {
            Field f = robocode._RobotBase.class.getDeclaredField("peer");
            f.setAccessible(true);
            peer = (IBasicRobotPeer) f.get(robot);
            if (!advanced) bindBasic();
            connect();
            lastTime = peer.getTime();
            boolean scan = apply(exchange("{\"type\":\"round\"," + meta() + ",\"status\":" + status() + "}"), false);
            while (true) {
                firePending();
                if (scan) peer.rescan(); else peer.execute();   // ends the turn; handlers run inside
                if (answered) {                                  // answered inside onScannedRobot
                    answered = false;
                    scan = answeredScan;
                } else {
                    scan = apply(exchange(tick()), false);
                }
            }
        } catch (RuntimeException e) {
            throw e;                               // Robocode's own death / round-end signals
        } catch (Exception e) {
            robot.out.println("robozoo bridge: " + e);
            e.printStackTrace(robot.out);
        }
    }

    private String tick() {
        long now = peer.getTime();
        if (now > lastTime + 1) skipped += (int) (now - lastTime - 1);
        lastTime = now;
        return "{\"type\":\"tick\"," + meta() + ",\"status\":" + status() + ",\"events\":" + drain() + "}";
    }

    private void firePending() {
        if (pendingFire > 0) peer.setFire(pendingFire);
        pendingFire = 0;
    }

    /**
     * A basic robot asks inside onScannedRobot (the lowest-priority handler, so every other event of
     * the turn is already collected): a shot its robozoo bot fired from on_scanned_robot (the answer
     * has a fire_assist_heading) is then fired from the handler, where Robocode applies its fire assist.
     */
    void scanned(ScannedRobotEvent e) {
        event(e);
        if (advanced || peer == null || answered) return;
        try {
            answeredScan = apply(exchange(tick()), true);
            answered = true;
        } catch (RuntimeException x) {
            throw x;
        } catch (Exception x) {
            robot.out.println("robozoo bridge: " + x);
        }
    }

    private String meta() {
        return "\"rtt_ns\":" + rttNs + ",\"skipped\":" + skipped;
    }

    private void bindBasic() throws Exception {
        Class<?> c = peer.getClass();
        moveImpl = method(c, "setMoveImpl");
        turnBodyImpl = method(c, "setTurnBodyImpl");
        turnGunImpl = method(c, "setTurnGunImpl");
        turnRadarImpl = method(c, "setTurnRadarImpl");
        Field cf = null;
        for (Class<?> k = c; k != null && cf == null; k = k.getSuperclass()) {
            try { cf = k.getDeclaredField("commands"); } catch (NoSuchFieldException ignored) { }
        }
        cf.setAccessible(true);
        commandsField = cf;
        Object commands = cf.get(peer);
        maxVelocity = commands.getClass().getMethod("setMaxVelocity", double.class);
        maxTurnRate = commands.getClass().getMethod("setMaxTurnRate", double.class);
    }

    private static Method method(Class<?> c, String name) throws NoSuchMethodException {
        for (Class<?> k = c; k != null; k = k.getSuperclass()) {
            try {
                Method m = k.getDeclaredMethod(name, double.class);
                m.setAccessible(true);
                return m;
            } catch (NoSuchMethodException ignored) { }
        }
        throw new NoSuchMethodException(name);
    }

    private static double num(Map<String, Object> m, String k, double dflt) {
        Object v = m.get(k);
        return v instanceof Double ? (Double) v : dflt;
    }

    private static boolean flag(Map<String, Object> m, String k) {
        return Boolean.TRUE.equals(m.get(k));
    }

    /** Apply an INTENT (px and degrees, + clockwise); returns its scan flag. */
    private boolean apply(Map<String, Object> i, boolean inScanHandler) throws Exception {
        if (i.containsKey("crashed")) robot.out.println("robozoo bot crashed: " + i.get("crashed"));
        double distance = num(i, "distance", peer.getDistanceRemaining());
        double body = Math.toRadians(num(i, "body_turn", Math.toDegrees(peer.getBodyTurnRemaining())));
        double gun = Math.toRadians(num(i, "gun_turn", Math.toDegrees(peer.getGunTurnRemaining())));
        double radar = Math.toRadians(num(i, "radar_turn", Math.toDegrees(peer.getRadarTurnRemaining())));
        double maxV = num(i, "max_velocity", Rules.MAX_VELOCITY);
        double maxTurn = Math.toRadians(num(i, "max_turn_rate", Rules.MAX_TURN_RATE));
        IStandardRobotPeer sp = (IStandardRobotPeer) peer;
        sp.setAdjustRadarForBodyTurn(flag(i, "adjust_radar_for_body"));   // body first: no coupling
        sp.setAdjustGunForBodyTurn(flag(i, "adjust_gun_for_body"));
        sp.setAdjustRadarForGunTurn(flag(i, "adjust_radar_for_gun"));
        if (advanced) {
            IAdvancedRobotPeer ap = (IAdvancedRobotPeer) peer;
            ap.setMaxVelocity(maxV);
            ap.setMaxTurnRate(maxTurn);
            ap.setMove(distance);
            ap.setTurnBody(body);
            ap.setTurnGun(gun);
            ap.setTurnRadar(radar);
        } else {
            Object commands = commandsField.get(peer);   // replaced by the engine every turn
            maxVelocity.invoke(commands, maxV);
            maxTurnRate.invoke(commands, maxTurn);
            moveImpl.invoke(peer, distance);
            turnBodyImpl.invoke(peer, body);
            turnGunImpl.invoke(peer, gun);
            turnRadarImpl.invoke(peer, radar);
        }
        double power = num(i, "fire_power", 0);
        if (power > 0 && inScanHandler && i.get("fire_assist_heading") instanceof Double) peer.setFire(power);
        else if (power > 0) pendingFire = power;
        return flag(i, "scan");
    }

    // -- what the robot knows ------------------------------------------------------------------------
    private String status() {
        IBasicRobotPeer p = peer;
        StringBuilder b = new StringBuilder(512);
        b.append("{\"name\":").append(Json.str(p.getName()));
        kv(b, "x", p.getX()); kv(b, "y", p.getY());
        kv(b, "heading", Math.toDegrees(p.getBodyHeading()));
        kv(b, "gun_heading", Math.toDegrees(p.getGunHeading()));
        kv(b, "radar_heading", Math.toDegrees(p.getRadarHeading()));
        kv(b, "velocity", p.getVelocity()); kv(b, "energy", p.getEnergy()); kv(b, "gun_heat", p.getGunHeat());
        kv(b, "distance_remaining", p.getDistanceRemaining());
        kv(b, "turn_remaining", Math.toDegrees(p.getBodyTurnRemaining()));
        kv(b, "gun_turn_remaining", Math.toDegrees(p.getGunTurnRemaining()));
        kv(b, "radar_turn_remaining", Math.toDegrees(p.getRadarTurnRemaining()));
        b.append(",\"others\":").append(p.getOthers());
        b.append(",\"time\":").append(p.getTime());
        b.append(",\"round_num\":").append(p.getRoundNum());
        b.append(",\"num_rounds\":").append(p.getNumRounds());
        kv(b, "battlefield_width", p.getBattleFieldWidth()); kv(b, "battlefield_height", p.getBattleFieldHeight());
        kv(b, "gun_cooling_rate", p.getGunCoolingRate());
        b.append(",\"alive\":").append(p.getEnergy() >= 0 ? "true" : "false");
        return b.append('}').toString();
    }

    private static void kv(StringBuilder b, String k, double v) {
        b.append(",\"").append(k).append("\":").append(Json.num(v));
    }

    private String drain() {
        StringBuilder b = new StringBuilder("[");
        synchronized (events) {
            for (int k = 0; k < events.size(); k++) b.append(k == 0 ? "" : ",").append(events.get(k));
            events.clear();
        }
        return b.append(']').toString();
    }

    // -- events (the handlers of the robot classes call these) -------------------------------------------
    void event(Event e) {
        String json = encode(e);
        if (json != null) synchronized (events) { events.add(json); }
    }

    void died(DeathEvent e) {
        event(e);
        try {
            send("{\"type\":\"death\"," + meta() + ",\"status\":" + status() + ",\"events\":" + drain() + "}");
        } catch (Exception x) { robot.out.println("robozoo bridge: " + x); }
    }

    void roundEnded(RoundEndedEvent e) {
        try {
            send("{\"type\":\"round_end\"," + meta() + ",\"event\":" + encode(e) + "}");
        } catch (Exception x) { robot.out.println("robozoo bridge: " + x); }
    }

    void battleEnded() {
        try { send("{\"type\":\"bye\"}"); } catch (Exception x) { robot.out.println("robozoo bridge: " + x); }
    }

    private static String bullet(Bullet u) {
        return "{\"owner\":" + Json.str(u.getName()) + ",\"power\":" + Json.num(u.getPower())
                + ",\"heading\":" + Json.num(u.getHeading()) + ",\"x\":" + Json.num(u.getX())
                + ",\"y\":" + Json.num(u.getY()) + ",\"victim\":" + Json.str(u.getVictim())
                + ",\"active\":" + u.isActive() + "}";
    }

    static String encode(Event e) {
        StringBuilder b = new StringBuilder(160);
        b.append("{\"time\":").append(e.getTime());
        if (e instanceof ScannedRobotEvent) {
            ScannedRobotEvent s = (ScannedRobotEvent) e;
            b.append(",\"type\":\"ScannedRobotEvent\",\"name\":").append(Json.str(s.getName()));
            kv(b, "bearing", s.getBearing()); kv(b, "distance", s.getDistance()); kv(b, "energy", s.getEnergy());
            kv(b, "heading", s.getHeading()); kv(b, "velocity", s.getVelocity());
        } else if (e instanceof HitByBulletEvent) {
            HitByBulletEvent h = (HitByBulletEvent) e;
            b.append(",\"type\":\"HitByBulletEvent\",\"name\":").append(Json.str(h.getName()));
            kv(b, "power", h.getPower()); kv(b, "bearing", h.getBearing()); kv(b, "heading", h.getHeading());
        } else if (e instanceof HitWallEvent) {
            b.append(",\"type\":\"HitWallEvent\""); kv(b, "bearing", ((HitWallEvent) e).getBearing());
        } else if (e instanceof HitRobotEvent) {
            HitRobotEvent h = (HitRobotEvent) e;
            b.append(",\"type\":\"HitRobotEvent\",\"name\":").append(Json.str(h.getName()));
            kv(b, "bearing", h.getBearing()); kv(b, "energy", h.getEnergy());
            b.append(",\"is_my_fault\":").append(h.isMyFault());
        } else if (e instanceof BulletHitEvent) {
            BulletHitEvent h = (BulletHitEvent) e;
            b.append(",\"type\":\"BulletHitEvent\",\"name\":").append(Json.str(h.getName()));
            kv(b, "energy", h.getEnergy()); b.append(",\"bullet\":").append(bullet(h.getBullet()));
        } else if (e instanceof BulletHitBulletEvent) {
            BulletHitBulletEvent h = (BulletHitBulletEvent) e;
            b.append(",\"type\":\"BulletHitBulletEvent\",\"bullet\":").append(bullet(h.getBullet()));
            b.append(",\"hit_bullet\":").append(bullet(h.getHitBullet()));
        } else if (e instanceof BulletMissedEvent) {
            b.append(",\"type\":\"BulletMissedEvent\",\"bullet\":").append(bullet(((BulletMissedEvent) e).getBullet()));
        } else if (e instanceof RobotDeathEvent) {
            b.append(",\"type\":\"RobotDeathEvent\",\"name\":").append(Json.str(((RobotDeathEvent) e).getName()));
        } else if (e instanceof WinEvent) {
            b.append(",\"type\":\"WinEvent\"");
        } else if (e instanceof DeathEvent) {
            b.append(",\"type\":\"DeathEvent\"");
        } else if (e instanceof SkippedTurnEvent) {
            b.append(",\"type\":\"SkippedTurnEvent\",\"skipped_turn\":").append(((SkippedTurnEvent) e).getSkippedTurn());
        } else if (e instanceof RoundEndedEvent) {
            RoundEndedEvent r = (RoundEndedEvent) e;
            b.append(",\"type\":\"RoundEndedEvent\",\"round\":").append(r.getRound());
            b.append(",\"turns\":").append(r.getTurns()).append(",\"total_turns\":").append(r.getTotalTurns());
        } else {
            return null;
        }
        return b.append('}').toString();
    }
}

/** Just enough JSON: flat objects of numbers (with Infinity/NaN), booleans, null and strings. */
final class Json {
    static String num(double v) {
        if (Double.isNaN(v)) return "NaN";
        if (Double.isInfinite(v)) return v > 0 ? "Infinity" : "-Infinity";
        return Double.toString(v);
    }

    static String str(String s) {
        if (s == null) return "null";
        StringBuilder b = new StringBuilder(s.length() + 2).append('"');
        for (char c : s.toCharArray()) {
            if (c == '"' || c == '\\') b.append('\\').append(c);
            else if (c < 0x20) b.append(String.format("\\u%04x", (int) c));
            else b.append(c);
        }
        return b.append('"').toString();
    }

    static Map<String, Object> parseObject(String s) {
        Map<String, Object> m = new HashMap<String, Object>();
        int[] p = {skip(s, 0)};
        expect(s, p, '{');
        p[0] = skip(s, p[0]);
        if (s.charAt(p[0]) == '}') return m;
        while (true) {
            p[0] = skip(s, p[0]);
            String k = string(s, p);
            p[0] = skip(s, p[0]);
            expect(s, p, ':');
            p[0] = skip(s, p[0]);
            m.put(k, value(s, p));
            p[0] = skip(s, p[0]);
            char c = s.charAt(p[0]++);
            if (c == '}') return m;
            if (c != ',') throw new IllegalArgumentException("bad JSON at " + (p[0] - 1) + ": " + s);
        }
    }

    private static int skip(String s, int i) {
        while (i < s.length() && Character.isWhitespace(s.charAt(i))) i++;
        return i;
    }

    private static void expect(String s, int[] p, char c) {
        if (s.charAt(p[0]) != c) throw new IllegalArgumentException("expected " + c + " at " + p[0] + ": " + s);
        p[0]++;
    }

    private static String string(String s, int[] p) {
        expect(s, p, '"');
        StringBuilder b = new StringBuilder();
        while (true) {
            char c = s.charAt(p[0]++);
            if (c == '"') return b.toString();
            if (c == '\\') {
                char e = s.charAt(p[0]++);
                switch (e) {
                    case 'n': b.append('\n'); break;
                    case 't': b.append('\t'); break;
                    case 'r': b.append('\r'); break;
                    case 'b': b.append('\b'); break;
                    case 'f': b.append('\f'); break;
                    case 'u': b.append((char) Integer.parseInt(s.substring(p[0], p[0] + 4), 16)); p[0] += 4; break;
                    default: b.append(e);
                }
            } else {
                b.append(c);
            }
        }
    }

    private static Object value(String s, int[] p) {
        char c = s.charAt(p[0]);
        if (c == '"') return string(s, p);
        if (c == '{' || c == '[') {                       // not used by INTENTs: skip it
            int depth = 0;
            boolean inStr = false;
            for (; p[0] < s.length(); p[0]++) {
                char d = s.charAt(p[0]);
                if (inStr) { if (d == '\\') p[0]++; else if (d == '"') inStr = false; continue; }
                if (d == '"') inStr = true;
                else if (d == '{' || d == '[') depth++;
                else if ((d == '}' || d == ']') && --depth == 0) { p[0]++; return null; }
            }
            throw new IllegalArgumentException("unterminated JSON: " + s);
        }
        int start = p[0];
        while (p[0] < s.length() && ",}] \t".indexOf(s.charAt(p[0])) < 0) p[0]++;
        String t = s.substring(start, p[0]);
        if (t.equals("true")) return Boolean.TRUE;
        if (t.equals("false")) return Boolean.FALSE;
        if (t.equals("null")) return null;
        if (t.equals("NaN")) return Double.NaN;
        if (t.equals("Infinity")) return Double.POSITIVE_INFINITY;
        if (t.equals("-Infinity")) return Double.NEGATIVE_INFINITY;
        return Double.parseDouble(t);
    }
}
