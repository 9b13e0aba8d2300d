/* export_filter.c: writes the seccomp filter of kfgrade's sandbox, as the BPF program
 * bubblewrap's --seccomp FD loads, to the file named by its argument. Built with
 * libseccomp (no hand-written BPF); grader/seccomp_filter.py builds and caches it.
 *
 * The filter allows everything but the kernel's attack surface that neither g++ nor a
 * keyframe program needs, which fails with EPERM (docs/sandbox.md says why each):
 * namespaces and mounts (the sandbox's own walls), tracing and other processes'
 * memory, the kernel's keyrings, BPF, perf events, userfaultfd and io_uring (the
 * usual doors to kernel exploits), modules, kexec, reboot, swap, the clock,
 * injecting keystrokes into a terminal, every socket but a Unix one (the network
 * namespace has no network, but vsock, for one, does not belong to it), memory no rlimit
 * counts (memfds, System V shared memory and message queues) and fallocate's modes that
 * reserve disk past a file's size. Another
 * architecture's system calls (a 32-bit int 0x80) are killed by libseccomp's
 * bad-architecture action. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <seccomp.h>
#include <stdio.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

static const char* const kDenied[] = {
    "perf_event_open", "keyctl", "add_key", "request_key", "bpf", "userfaultfd",
    "io_uring_setup", "io_uring_enter", "io_uring_register",
    "unshare", "setns", "mount", "umount2", "pivot_root", "chroot",
    "fsopen", "fsconfig", "fsmount", "fspick", "move_mount", "open_tree", "mount_setattr",
    "ptrace", "process_vm_readv", "process_vm_writev", "kcmp",
    "kexec_load", "kexec_file_load", "init_module", "finit_module", "delete_module",
    "reboot", "swapon", "swapoff", "acct", "quotactl", "syslog", "vhangup",
    "open_by_handle_at", "name_to_handle_at", "lookup_dcookie", "uselib", "iopl", "ioperm",
    "settimeofday", "clock_settime", "clock_adjtime", "adjtimex",
    /* memory that no rlimit of the process counts (RLIMIT_AS sees only what is mapped):
     * memfds grown without a mapping, System V shared memory that outlives its process,
     * message queues. POSIX shared memory is /dev/shm, a sized tmpfs. */
    "memfd_create", "memfd_secret", "shmget", "shmat", "msgget", "mq_open",
};

/* clone's flags that make a namespace: refused like unshare. */
static const unsigned long kNamespaceFlags[] = {
    CLONE_NEWNS, CLONE_NEWUSER, CLONE_NEWPID, CLONE_NEWNET, CLONE_NEWIPC, CLONE_NEWUTS, CLONE_NEWCGROUP,
};

int main(int argc, char** argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: export_filter OUT\n");
        return 2;
    }
    scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ALLOW);
    if (!ctx) return 1;
    int failed = 0;
    for (size_t i = 0; i < sizeof kDenied / sizeof *kDenied; ++i) {
        const int nr = seccomp_syscall_resolve_name(kDenied[i]);
        if (nr == __NR_SCMP_ERROR || seccomp_rule_add(ctx, SCMP_ACT_ERRNO(EPERM), nr, 0) != 0) {
            fprintf(stderr, "export_filter: cannot deny %s\n", kDenied[i]);
            failed = 1;
        }
    }
    for (size_t i = 0; i < sizeof kNamespaceFlags / sizeof *kNamespaceFlags; ++i)
        failed |= seccomp_rule_add(ctx, SCMP_ACT_ERRNO(EPERM), SCMP_SYS(clone), 1,
                                   SCMP_A0(SCMP_CMP_MASKED_EQ, kNamespaceFlags[i], kNamespaceFlags[i])) != 0;
    /* clone3 passes its flags in memory, where a filter cannot look: ENOSYS makes glibc
     * fall back to clone, whose flags the rules above see. */
    failed |= seccomp_rule_add(ctx, SCMP_ACT_ERRNO(ENOSYS), SCMP_SYS(clone3), 0) != 0;
    failed |= seccomp_rule_add(ctx, SCMP_ACT_ERRNO(EPERM), SCMP_SYS(ioctl), 1,
                               SCMP_A1(SCMP_CMP_MASKED_EQ, 0xffffffffu, TIOCSTI)) != 0;
    /* fallocate with a mode (FALLOC_FL_KEEP_SIZE above all) reserves disk past a file's
     * size, where RLIMIT_FSIZE does not look: only mode 0, which grows the size, is left. */
    failed |= seccomp_rule_add(ctx, SCMP_ACT_ERRNO(EPERM), SCMP_SYS(fallocate), 1,
                               SCMP_A1(SCMP_CMP_NE, 0)) != 0;
    /* Sockets of any family but AF_UNIX: AF_VSOCK reaches a VM's host whatever the network
     * namespace, and no other family has anything to reach here. */
    failed |= seccomp_rule_add(ctx, SCMP_ACT_ERRNO(EPERM), SCMP_SYS(socket), 1,
                               SCMP_A0(SCMP_CMP_NE, AF_UNIX)) != 0;
    failed |= seccomp_rule_add(ctx, SCMP_ACT_ERRNO(EPERM), SCMP_SYS(socketpair), 1,
                               SCMP_A0(SCMP_CMP_NE, AF_UNIX)) != 0;
    const int fd = open(argv[1], O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (failed || fd < 0 || seccomp_export_bpf(ctx, fd) != 0 || close(fd) != 0) {
        fprintf(stderr, "export_filter: the filter was not written\n");
        return 1;
    }
    seccomp_release(ctx);
    return 0;
}
