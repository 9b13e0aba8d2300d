package kfgrade;

import de.jplag.GreedyStringTiling;
import de.jplag.JPlagComparison;
import de.jplag.Language;
import de.jplag.ParsingException;
import de.jplag.Submission;
import de.jplag.SubmissionSet;
import de.jplag.SubmissionSetBuilder;
import de.jplag.exceptions.ExitException;
import de.jplag.options.JPlagOptions;

import java.io.File;
import java.io.PrintStream;
import java.nio.charset.StandardCharsets;
import java.util.List;
import java.util.Set;
import java.util.stream.IntStream;

/**
 * The near-identical pairs of a class, for kfgrade's class summary (grader/batch/similarity.py
 * runs it): JPlag's tokens and Greedy String Tiling, with the template as base code, so that
 * what two files share through the template is no match. JPlag's own run() gives its pairs only
 * at the end; this prints each pair at or above the threshold as soon as it is compared, so a
 * run stopped at its time limit has given the pairs it found by then.
 *
 * <pre>java -cp 'DIR/*' kfgrade.NearIdentical LANGUAGE SUBMISSIONS BASE_CODE MINIMUM_TOKEN_MATCH THRESHOLD</pre>
 *
 * LANGUAGE is cpp (JPlag's C/C++ scanner) or cpp2 (its C++14 parser); SUBMISSIONS a folder of
 * one file a submission; BASE_CODE a folder with the template, or - for none. Prints, a line
 * each, tab-separated: "unparsed NAME" for a file JPlag could not read (it is compared with
 * nothing), "short NAME" for one of fewer tokens than the minimum match (nothing to compare),
 * "pair A B SIMILARITY" (JPlag's average similarity, 0..1), and "done" last. Exit status 2 for
 * a usage error, 1 when JPlag failed.
 */
public final class NearIdentical {
    private NearIdentical() {
    }

    private static boolean scans(Language language, Submission submission) {
        try {
            language.parse(Set.copyOf(submission.getFiles()));
            return true;
        } catch (ParsingException | RuntimeException e) {
            return false;
        }
    }

    public static void main(String[] args) {
        PrintStream out = new PrintStream(System.out, false, StandardCharsets.UTF_8);
        if (args.length != 5) {
            System.err.println("usage: NearIdentical cpp|cpp2 SUBMISSIONS BASE_CODE MINIMUM_TOKEN_MATCH THRESHOLD");
            System.exit(2);
        }
        Language language = switch (args[0]) {
            case "cpp" -> new de.jplag.cpp.Language();
            case "cpp2" -> new de.jplag.cpp2.CPPLanguage();
            default -> null;
        };
        if (language == null) {
            System.err.println("unknown language " + args[0] + " (cpp or cpp2)");
            System.exit(2);
        }
        double threshold = Double.parseDouble(args[4]);
        JPlagOptions options = new JPlagOptions(language, Set.of(new File(args[1])), Set.of())
                .withMinimumTokenMatch(Integer.parseInt(args[3]));
        if (!args[2].equals("-")) {
            options = options.withBaseCodeSubmissionDirectory(new File(args[2]));
        }
        SubmissionSet set;
        try {
            set = new SubmissionSetBuilder(language, options).buildSubmissionSet();
        } catch (ExitException e) {
            System.err.println("JPlag: " + e.getMessage());
            System.exit(1);
            return;
        }
        for (Submission invalid : set.getInvalidSubmissions()) {
            // JPlag leaves out a file it cannot scan and one of fewer tokens than the minimum
            // match; only the first is worth a word (the second can share nothing with anyone)
            out.println((scans(language, invalid) ? "short\t" : "unparsed\t") + invalid.getName());
        }
        out.flush();
        GreedyStringTiling tiling = new GreedyStringTiling(options);
        List<Submission> submissions = set.getSubmissions();
        if (set.hasBaseCode()) {
            submissions.parallelStream()
                    .forEach(s -> s.setBaseCodeComparison(tiling.generateBaseCodeMarking(s, set.getBaseCode())));
        }
        int count = submissions.size();
        IntStream.range(0, count).parallel().forEach(i -> {
            for (int j = i + 1; j < count; j++) {
                JPlagComparison comparison = tiling.compare(submissions.get(i), submissions.get(j));
                if (comparison.similarity() >= threshold) {
                    synchronized (out) {
                        out.printf("pair\t%s\t%s\t%.4f%n", comparison.firstSubmission().getName(),
                                comparison.secondSubmission().getName(), comparison.similarity());
                        out.flush();
                    }
                }
            }
        });
        out.println("done");
        out.flush();
    }
}
